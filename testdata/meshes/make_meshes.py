"""Writes pyramid.stl (ASCII), pyramid_binary.stl, pyramid.gltf (embedded buffer),
pyramid_external.gltf + pyramid.bin and pyramid.glb."""
import base64, json, struct

V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 0.5)]
F = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]

def normal(f):
    a, b, c = (V[i] for i in f)
    u = [b[k] - a[k] for k in range(3)]; v = [c[k] - a[k] for k in range(3)]
    n = [u[1]*v[2]-u[2]*v[1], u[2]*v[0]-u[0]*v[2], u[0]*v[1]-u[1]*v[0]]
    l = sum(x*x for x in n) ** 0.5
    return [x / l for x in n]

with open("pyramid.stl", "w") as s:
    s.write("solid pyramid\n")
    for f in F:
        n = normal(f)
        s.write("  facet normal %g %g %g\n    outer loop\n" % tuple(n))
        for i in f:
            s.write("      vertex %g %g %g\n" % V[i])
        s.write("    endloop\n  endfacet\n")
    s.write("endsolid pyramid\n")

with open("pyramid_binary.stl", "wb") as s:
    s.write(b"binary STL written by make_meshes.py".ljust(80, b" "))
    s.write(struct.pack("<I", len(F)))
    for f in F:
        s.write(struct.pack("<3f", *normal(f)))
        for i in f:
            s.write(struct.pack("<3f", *V[i]))
        s.write(struct.pack("<H", 0))

pos = b"".join(struct.pack("<3f", *v) for v in V)
idx = b"".join(struct.pack("<3H", *f) for f in F)
idx += b"\0" * (-len(idx) % 4)
buf = pos + idx

def gltf(uri):
    g = {
        "asset": {"version": "2.0", "generator": "make_meshes.py"},
        "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [0, 0, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": 24, "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0.5]},
            {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"},
        ],
    }
    if uri:
        g["buffers"][0]["uri"] = uri
    return g

with open("pyramid.gltf", "w") as s:
    json.dump(gltf("data:application/octet-stream;base64," + base64.b64encode(buf).decode()), s, indent=1)

with open("pyramid.bin", "wb") as s:
    s.write(buf)
with open("pyramid_external.gltf", "w") as s:
    json.dump(gltf("pyramid.bin"), s, indent=1)

j = json.dumps(gltf(None)).encode()
j += b" " * (-len(j) % 4)
with open("pyramid.glb", "wb") as s:
    s.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(j) + 8 + len(buf)))
    s.write(struct.pack("<II", len(j), 0x4E4F534A) + j)
    s.write(struct.pack("<II", len(buf), 0x004E4942) + buf)
