#!/usr/bin/env python3
"""Writes examples/assets/textured_sphere.gltf: a UV sphere (32 rings) with its exact normals
and texture coordinates on a floor quad, both with a base-colour texture (64 x 64 checkers),
the floor with a normal map (grooves between its tiles), a cut-out quad behind the sphere
(alphaMode MASK: a disc in an RGBA texture), a tetrahedron with vertex colours (COLOR_0), all
images embedded as PNG data URIs, no light (the loader then adds glTF viewers' white
environment) and a perspective camera. Run from the repository root; the output is
committed."""
import base64, json, math, struct, zlib

def png(w, h, rgb, channels=3):
    raw = b"".join(b"\0" + bytes(rgb[y * w * channels:(y + 1) * w * channels]) for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    kind = 2 if channels == 3 else 6
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, kind, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))

def checker(n, a, b):
    return [c for y in range(n) for x in range(n) for c in (a if (x // 8 + y // 8) % 2 else b)]

rings = 32
pos, nor, uv, idx = [], [], [], []
for j in range(rings + 1):
    t = math.pi * j / rings
    for i in range(2 * rings + 1):
        p = 2 * math.pi * i / (2 * rings)
        d = (math.sin(t) * math.sin(p), math.cos(t), -math.sin(t) * math.cos(p))
        pos.append((d[0], d[1] + 1.0, d[2])); nor.append(d); uv.append((i / (2 * rings), j / rings))
row = 2 * rings + 1
for j in range(rings):
    for i in range(2 * rings):
        a, b, c, d = j * row + i, (j + 1) * row + i, (j + 1) * row + i + 1, j * row + i + 1
        idx += [a, d, b, b, d, c]
floor = [(-4, 0, -4), (4, 0, -4), (4, 0, 4), (-4, 0, 4)]
fuv = [(0, 0), (4, 0), (4, 4), (0, 4)]
buf = b""
views, accessors = [], []
def add(data, fmt, count, comp, typ, target, minmax=None):
    global buf
    while len(buf) % 4: buf += b"\0"
    views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data), "target": target})
    buf += data
    acc = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": typ}
    if minmax: acc["min"], acc["max"] = minmax
    accessors.append(acc)
    return len(accessors) - 1
f32 = lambda v: b"".join(struct.pack("<" + "f" * len(x), *x) for x in v)
def mesh_accessors(p, n, t, i, material, colors=None):
    lo = [min(q[k] for q in p) for k in range(3)]; hi = [max(q[k] for q in p) for k in range(3)]
    a = {"POSITION": add(f32(p), None, len(p), 5126, "VEC3", 34962, (lo, hi))}
    if t: a["TEXCOORD_0"] = add(f32(t), None, len(t), 5126, "VEC2", 34962)
    if n: a["NORMAL"] = add(f32(n), None, len(n), 5126, "VEC3", 34962)
    if colors: a["COLOR_0"] = add(f32(colors), None, len(colors), 5126, "VEC4", 34962)
    ind = add(struct.pack("<%dI" % len(i), *i), None, len(i), 5125, "SCALAR", 34963)
    return {"attributes": a, "indices": ind, "material": material}
sphere = mesh_accessors(pos, nor, uv, idx, 0)
ground = mesh_accessors([tuple(map(float, q)) for q in floor], [(0.0, 1.0, 0.0)] * 4, [tuple(map(float, q)) for q in fuv], [0, 2, 1, 0, 3, 2], 1)
# A cut-out quad standing behind the sphere (facing +z, the camera), and a tetrahedron.
fence = mesh_accessors([(-3.0, 0.0, -2.5), (-1.0, 0.0, -2.5), (-1.0, 2.0, -2.5), (-3.0, 2.0, -2.5)],
                       [(0.0, 0.0, 1.0)] * 4, [(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)], [0, 1, 2, 0, 2, 3], 2)
tp = [(1.4, 0.0, -1.1), (2.4, 0.0, -1.1), (1.9, 0.0, -2.0), (1.9, 1.0, -1.4)]
tet_faces = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3)]
tet_p, tet_c = [], []
palette = [(1.0, 0.1, 0.1, 1.0), (0.1, 1.0, 0.1, 1.0), (0.1, 0.1, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0)]
for f in tet_faces:
    for v in f:
        tet_p.append(tp[v]); tet_c.append(palette[v])
tetra = mesh_accessors(tet_p, None, None, list(range(12)), 3, tet_c)

def disc(n):
    out = []
    for y in range(n):
        for x in range(n):
            r = math.hypot(x + 0.5 - n / 2, y + 0.5 - n / 2) / (n / 2)
            out += [60, 150, 70, 255 if r < 0.9 else 0]
    return out

def grooves(n):
    # Normal map (linear): +x right, +y up in the image; grooves along the tile edges (every
    # 8 texels) tilt the normal toward the groove's centre.
    out = []
    for y in range(n):
        for x in range(n):
            dx = {0: -0.6, 7: 0.6}.get(x % 8, 0.0)
            dy = {0: 0.6, 7: -0.6}.get(y % 8, 0.0)
            l = math.sqrt(dx * dx + dy * dy + 1.0)
            out += [round((v / l * 0.5 + 0.5) * 255) for v in (dx, dy, 1.0)]
    return out

uri = lambda data, mime: "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())
gltf = {
    "asset": {"version": "2.0", "generator": "strahl tools/assets/make_textured_sphere.py"},
    "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3, 4]}],
    "nodes": [{"name": "sphere", "mesh": 0}, {"name": "floor", "mesh": 1},
              {"name": "fence", "mesh": 2}, {"name": "tetrahedron", "mesh": 3},
              {"name": "camera", "camera": 0, "translation": [0.0, 1.6, 4.5],
               "rotation": [-0.0871557, 0.0, 0.0, 0.9961947]}],
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.0, "znear": 0.1}}],
    "meshes": [{"name": "sphere", "primitives": [sphere]}, {"name": "floor", "primitives": [ground]},
               {"name": "fence", "primitives": [fence]}, {"name": "tetrahedron", "primitives": [tetra]}],
    "materials": [
        {"name": "painted", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 0.6}},
        {"name": "tiles", "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}, "metallicFactor": 0.0, "roughnessFactor": 1.0},
         "normalTexture": {"index": 3, "scale": 1.0}},
        {"name": "leaf", "alphaMode": "MASK", "alphaCutoff": 0.5,
         "pbrMetallicRoughness": {"baseColorTexture": {"index": 2}, "metallicFactor": 0.0, "roughnessFactor": 1.0}},
        {"name": "painted_vertices", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
    "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}, {"source": 2, "sampler": 0}, {"source": 3, "sampler": 0}],
    "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
    "images": [{"uri": uri(png(64, 64, checker(64, (200, 60, 40), (240, 220, 180))), "image/png")},
               {"uri": uri(png(64, 64, checker(64, (90, 90, 100), (200, 200, 200))), "image/png")},
               {"uri": uri(png(32, 32, disc(32), 4), "image/png")},
               {"uri": uri(png(64, 64, grooves(64)), "image/png")}],
    "buffers": [{"byteLength": len(buf), "uri": uri(buf, "application/octet-stream")}],
    "bufferViews": views, "accessors": accessors,
}
with open("examples/assets/textured_sphere.gltf", "w") as out:
    json.dump(gltf, out, indent=1)

# The same model twice more, for the tests: with external images (files beside the .gltf) and
# as a GLB (images in buffer views of its binary chunk).
import copy, os
os.makedirs("tests/scenes/textured", exist_ok=True)
pngs = [base64.b64decode(im["uri"].split(",", 1)[1]) for im in gltf["images"]]
ext = copy.deepcopy(gltf)
for k, data in enumerate(pngs):
    name = "image%d.png" % k
    with open("tests/scenes/textured/" + name, "wb") as f:
        f.write(data)
    ext["images"][k] = {"uri": name}
with open("tests/scenes/textured/textured_sphere_external.gltf", "w") as out:
    json.dump(ext, out, indent=1)
glb = copy.deepcopy(gltf)
bin_ = bytearray(buf)
glb_views = glb["bufferViews"]
for k, data in enumerate(pngs):
    while len(bin_) % 4:
        bin_ += b"\0"
    glb_views.append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(data)})
    bin_ += data
    glb["images"][k] = {"bufferView": len(glb_views) - 1, "mimeType": "image/png"}
while len(bin_) % 4:
    bin_ += b"\0"
glb["buffers"] = [{"byteLength": len(bin_)}]
js = json.dumps(glb).encode()
while len(js) % 4:
    js += b" "
body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(bin_), 0x004E4942) + bytes(bin_)
with open("tests/scenes/textured/textured_sphere.glb", "wb") as out:
    out.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
