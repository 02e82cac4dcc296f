#!/usr/bin/env python3
"""Writes a tiny valid .glb (a tetrahedron with normals, indices, a material and
a node hierarchy): the glTF fuzzer's seed, small enough to mutate quickly."""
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
js = json.dumps(gltf).encode()
js += b" " * (-len(js) % 4)
binary += b"\0" * (-len(binary) % 4)
out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(binary))
out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
open(sys.argv[1], "wb").write(out)
