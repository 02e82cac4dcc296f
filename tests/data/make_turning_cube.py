#!/usr/bin/env python3
"""Writes tests/data/turning_cube.gltf: a unit cube on a node 'body' at
(0, 1, 0) with a child node 'head' holding it; animation 'turn' turns 'head'
90 degrees about y over 1 s (LINEAR, 3 keys) and moves it 0.1 along x
(2 keys); animation 'hop' is a STEP translation of 'head' 0.2 up at 0.5 s.
Run from anywhere; the output is committed (tests read it)."""
import base64, json, math, os, struct

pos = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
nrm = [tuple(c / math.sqrt(0.75) for c in p) for p in pos]
idx = [0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
       2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5]
t_turn = [0.0, 0.5, 1.0]
def quat_y(deg):
    h = math.radians(deg) / 2
    return (0.0, math.sin(h), 0.0, math.cos(h))
r_turn = [quat_y(0), quat_y(45), quat_y(90)]
t_move = [0.0, 1.0]
v_move = [(0, 0, 0), (0.1, 0, 0)]
t_hop = [0.0, 0.5]
v_hop = [(0, 0, 0), (0, 0.2, 0)]

chunks = []
def add(fmt, values):
    data = b"".join(struct.pack("<" + fmt, *v) if isinstance(v, tuple) else struct.pack("<" + fmt, v) for v in values)
    while len(data) % 4:
        data += b"\0"
    chunks.append(data)
    return len(chunks) - 1

views = [add("fff", pos), add("fff", nrm), add("H", idx), add("f", t_turn), add("ffff", r_turn),
         add("f", t_move), add("fff", v_move), add("f", t_hop), add("fff", v_hop)]
buf = b""
bufferViews = []
for c in chunks:
    bufferViews.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(c)})
    buf += c
F, H = 5126, 5123
acc = [
    {"bufferView": 0, "componentType": F, "count": 8, "type": "VEC3", "min": [-0.5] * 3, "max": [0.5] * 3},
    {"bufferView": 1, "componentType": F, "count": 8, "type": "VEC3"},
    {"bufferView": 2, "componentType": H, "count": 36, "type": "SCALAR"},
    {"bufferView": 3, "componentType": F, "count": 3, "type": "SCALAR", "min": [0.0], "max": [1.0]},
    {"bufferView": 4, "componentType": F, "count": 3, "type": "VEC4"},
    {"bufferView": 5, "componentType": F, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0]},
    {"bufferView": 6, "componentType": F, "count": 2, "type": "VEC3"},
    {"bufferView": 7, "componentType": F, "count": 2, "type": "SCALAR", "min": [0.0], "max": [0.5]},
    {"bufferView": 8, "componentType": F, "count": 2, "type": "VEC3"},
]
gltf = {
    "asset": {"version": "2.0", "generator": "tests/data/make_turning_cube.py"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "body", "translation": [0, 1, 0], "children": [1]},
              {"name": "head", "mesh": 0}],
    "meshes": [{"name": "cube", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
    "accessors": acc,
    "bufferViews": bufferViews,
    "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
    "animations": [
        {"name": "turn",
         "samplers": [{"input": 3, "output": 4, "interpolation": "LINEAR"},
                      {"input": 5, "output": 6, "interpolation": "LINEAR"}],
         "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                      {"sampler": 1, "target": {"node": 1, "path": "translation"}}]},
        {"name": "hop",
         "samplers": [{"input": 7, "output": 8, "interpolation": "STEP"}],
         "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]},
    ],
}
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "turning_cube.gltf")
with open(out, "w") as f:
    json.dump(gltf, f, indent=1)
print("wrote", out)
