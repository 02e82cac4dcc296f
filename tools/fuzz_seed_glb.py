#!/usr/bin/env python3
"""Writes a tiny valid .glb (a tetrahedron with normals, indices, a material and
a node hierarchy and an animation): the glTF fuzzer's seed, small enough to mutate quickly."""
import json, struct, sys

pos = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
nrm = [-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1]
idx = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
binary = struct.pack("<12f", *pos) + struct.pack("<12f", *nrm) + struct.pack("<12H", *idx)
gltf = {
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"children": [1], "translation": [0, 1, 0]}, {"mesh": 0, "scale": [2, 2, 2]}],
    "meshes": [{"name": "tet", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1},
                                               "indices": 2, "material": 0}]}],
    "materials": [{"name": "scalp", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.2, 1]}}],
    "buffers": [{"byteLength": len(binary)}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 96, "byteLength": 24}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 1]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"}],
}
# An animation of the child node (scene motion reads it): two rotation keys
# and a STEP translation.
times = struct.pack("<2f", 0.0, 1.0)
rots = struct.pack("<8f", 0, 0, 0, 1, 0, 0.7071, 0, 0.7071)
moves = struct.pack("<6f", 0, 0, 0, 0.1, 0, 0)
for data, count, kind in ((times, 2, "SCALAR"), (rots, 2, "VEC4"), (moves, 2, "VEC3")):
    gltf["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(data)})
    gltf["accessors"].append({"bufferView": len(gltf["bufferViews"]) - 1, "componentType": 5126,
                              "count": count, "type": kind})
    binary += data
gltf["buffers"][0]["byteLength"] = len(binary)
gltf["animations"] = [{"name": "turn",
                       "samplers": [{"input": 3, "output": 4},
                                    {"input": 3, "output": 5, "interpolation": "STEP"}],
                       "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                                    {"sampler": 1, "target": {"node": 1, "path": "translation"}}]}]
js = json.dumps(gltf).encode()
js += b" " * (-len(js) % 4)
binary += b"\0" * (-len(binary) % 4)
out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(binary))
out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
open(sys.argv[1], "wb").write(out)
