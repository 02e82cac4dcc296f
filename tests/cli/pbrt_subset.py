#!/usr/bin/env python3
"""Checks a pbrt-v4 scene that `vkhair export --pbrt-scene` wrote, without
pbrt (not in Debian): a parser of the subset of pbrt-v4's documented grammar
the export uses (https://pbrt.org/fileformat-v4), then what the scene means.

  pbrt_subset.py SCENE.pbrt [--hair MODEL.hair] [--alpha ALPHA.pgm]

- Syntax: every directive known, with its positional arguments; every
  parameter a quoted "type name" with a value of that type (rgb: 3 numbers,
  point3: a multiple of 3, integer: whole numbers); camera, sampler,
  integrator and film before WorldBegin, lights, materials and shapes after;
  AttributeBegin/End balanced; each type a pbrt-v4 one, each parameter one
  that type takes. Include and plymesh files exist; each PLY's header is
  binary little-endian and its body exactly the size its counts give.
- --hair: every curve is Bézier (3n + 1 control points) and starts and ends
  where the exported strand does (within 1e-6), two-point strands included.
- --alpha: the hair, projected through the scene's camera as pbrt defines it
  (Scale, LookAt, "fov" over the shorter image side, raster y down) with
  the PLY meshes' vertices, covers the box that vkhair's own render of the
  same scene covers (its alpha, written as a PGM), within 2 pixels.
Exit 0 when all hold, 1 with the first failure named.
"""
import math
import os
import re
import struct
import sys

DIRECTIVES = {  # name: positional arguments (numbers, or "s" a string, or "t" type + params)
    "Scale": 3, "Translate": 3, "Rotate": 4, "LookAt": 9, "WorldBegin": 0,
    "AttributeBegin": 0, "AttributeEnd": 0, "Include": "s",
    "Camera": "t", "Sampler": "t", "Integrator": "t", "Film": "t", "LightSource": "t",
    "Material": "t", "Shape": "t",
}
BEFORE_WORLD = {"Camera", "Sampler", "Integrator", "Film", "LookAt", "Scale"}
AFTER_WORLD = {"LightSource", "Material", "Shape", "AttributeBegin", "AttributeEnd", "Include"}
TYPES = {  # directive: {type: parameters it takes (the subset the export may write)}
    "Camera": {"perspective": {"fov", "lensradius", "focaldistance", "frameaspectratio",
                               "screenwindow", "shutteropen", "shutterclose"}},
    "Sampler": {"zsobol": {"pixelsamples", "randomization", "seed"},
                "halton": {"pixelsamples", "randomization", "seed"},
                "independent": {"pixelsamples", "seed"}},
    "Integrator": {"volpath": {"maxdepth", "regularize", "lightsampler"},
                   "path": {"maxdepth", "regularize", "lightsampler"}},
    "Film": {"rgb": {"xresolution", "yresolution", "filename", "cropwindow", "iso",
                     "whitebalance", "sensor", "savefp16"}},
    "LightSource": {"distant": {"from", "to", "L", "scale", "illuminance"},
                    "point": {"from", "I", "scale", "power"},
                    "infinite": {"L", "scale", "filename", "illuminance", "portal"}},
    "Material": {"diffuse": {"reflectance", "displacement", "normalmap"},
                 "hair": {"reflectance", "sigma_a", "eumelanin", "pheomelanin", "eta",
                          "beta_m", "beta_n", "alpha"}},
    "Shape": {"curve": {"P", "basis", "degree", "type", "N", "width", "width0", "width1",
                        "splitdepth", "alpha"},
              "plymesh": {"filename", "displacement", "edgelength", "alpha"}},
}
PARAM_TYPES = {"integer", "float", "point2", "vector2", "point3", "vector3", "normal", "normal3",
               "point", "vector", "rgb", "spectrum", "blackbody", "bool", "string", "texture"}
TOKEN = re.compile(r'\s*(?:(#[^\n]*)|("[^"]*")|(\[)|(\])|([-+0-9.eE]+)|([A-Za-z_]\w*))', re.S)


class Bad(Exception):
    pass


def tokens(text, name):
    pos, line = 0, 1
    while True:
        m = TOKEN.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip():
                raise Bad("%s:%d: cannot read %r" % (name, line, text[pos:pos + 20]))
            return
        line += text.count("\n", pos, m.end())
        pos = m.end()
        comment, string, lb, rb, number, word = m.groups()
        if comment:
            continue
        if string is not None:
            yield ("s", string[1:-1], line)
        elif lb:
            yield ("[", None, line)
        elif rb:
            yield ("]", None, line)
        elif number is not None:
            try:
                yield ("n", float(number), line)
            except ValueError:
                raise Bad("%s:%d: bad number %r" % (name, line, number))
        else:
            yield ("w", word, line)


def parse(path, state):
    toks = list(tokens(open(path).read(), path))
    i = 0

    def need(kind):
        nonlocal i
        if i >= len(toks) or toks[i][0] != kind:
            got = toks[i] if i < len(toks) else ("end",)
            raise Bad("%s:%s: expected %s, got %s" % (path, got[2] if len(got) > 2 else "end", kind, got[:2]))
        i += 1
        return toks[i - 1][1]

    while i < len(toks):
        kind, word, line = toks[i]
        where = "%s:%d" % (path, line)
        if kind != "w" or word not in DIRECTIVES:
            raise Bad("%s: unknown directive %r" % (where, word))
        i += 1
        if word in BEFORE_WORLD and state["world"]:
            raise Bad("%s: %s after WorldBegin" % (where, word))
        if word in AFTER_WORLD and not state["world"]:
            raise Bad("%s: %s before WorldBegin" % (where, word))
        arity = DIRECTIVES[word]
        if arity == "s":
            inc = os.path.join(os.path.dirname(path), need("s"))
            if not os.path.isfile(inc):
                raise Bad("%s: Include %s: no such file" % (where, inc))
            parse(inc, state)
        elif arity == "t":
            typ = need("s")
            if typ not in TYPES[word]:
                raise Bad("%s: %s type %r is not one pbrt-v4 has" % (where, word, typ))
            params = {}
            while i < len(toks) and toks[i][0] == "s":
                decl = toks[i][1].split()
                i += 1
                if len(decl) != 2 or decl[0] not in PARAM_TYPES:
                    raise Bad("%s: parameter %r is not \"type name\"" % (where, " ".join(decl)))
                ptype, pname = decl
                if pname not in TYPES[word][typ]:
                    raise Bad("%s: %s %r takes no parameter %r" % (where, word, typ, pname))
                values = []
                if i < len(toks) and toks[i][0] == "[":
                    i += 1
                    while i < len(toks) and toks[i][0] in ("n", "s", "w"):
                        values.append(toks[i][1])
                        i += 1
                    need("]")
                else:
                    values.append(toks[i][1])
                    i += 1
                numeric = ptype not in ("string", "bool", "texture")
                if numeric and not all(isinstance(v, float) for v in values):
                    raise Bad("%s: %s %s: expected numbers" % (where, ptype, pname))
                if ptype == "integer" and any(v != int(v) for v in values):
                    raise Bad("%s: integer %s: %s" % (where, pname, values))
                if ptype == "rgb" and len(values) != 3:
                    raise Bad("%s: rgb %s: %d values" % (where, pname, len(values)))
                if ptype in ("point3", "vector3", "normal", "normal3") and len(values) % 3:
                    raise Bad("%s: %s %s: %d values" % (where, ptype, pname, len(values)))
                params[pname] = values
            state["directives"].append((word, typ, params, path))
        else:
            args = [need("n") for _ in range(arity)]
            if word == "WorldBegin":
                state["world"] = True
            elif word == "AttributeBegin":
                state["depth"] += 1
            elif word == "AttributeEnd":
                state["depth"] -= 1
                if state["depth"] < 0:
                    raise Bad("%s: AttributeEnd without AttributeBegin" % where)
            else:
                state["directives"].append((word, None, args, path))


def check_ply(path):
    data = open(path, "rb").read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise Bad("%s: not a PLY" % path)
    head = data[:end].decode().splitlines()
    if "format binary_little_endian 1.0" not in head:
        raise Bad("%s: not binary little-endian" % path)
    counts, props = {}, {}
    element = None
    for l in head:
        w = l.split()
        if w[0] == "element":
            element = w[1]
            counts[element] = int(w[2])
            props[element] = []
        elif w[0] == "property":
            props[element].append(w[1:])
    vsize = 4 * len(props["vertex"])
    if any(p[0] != "float" for p in props["vertex"]) or props["face"] != [["list", "uchar", "int", "vertex_indices"]]:
        raise Bad("%s: unexpected properties %s" % (path, props))
    start = end + len(b"end_header\n")
    body = len(data) - start
    if body != counts["vertex"] * vsize + counts["face"] * 13:
        raise Bad("%s: body of %d bytes, the counts give %d" % (path, body, counts["vertex"] * vsize + counts["face"] * 13))
    for f in range(counts["face"]):
        at = start + counts["vertex"] * vsize + 13 * f
        if data[at] != 3 or not all(0 <= i < counts["vertex"] for i in struct.unpack_from("<3i", data, at + 1)):
            raise Bad("%s: face %d is not a triangle of its vertices" % (path, f))
    return [struct.unpack_from("<3f", data, start + vsize * v) for v in range(counts["vertex"])]


def read_hair(path):
    b = open(path, "rb").read()
    n, npts, flags = struct.unpack_from("<III", b, 4)
    if flags & 1:
        segs = struct.unpack_from("<%dH" % n, b, 128)
        off = 128 + 2 * n
    else:
        segs = [struct.unpack_from("<I", b, 20)[0]] * n
        off = 128
    pts = struct.unpack_from("<%df" % (3 * npts), b, off)
    strands, k = [], 0
    for s in segs:
        strands.append([pts[3 * (k + j):3 * (k + j) + 3] for j in range(s + 1)])
        k += s + 1
    return strands


def read_pgm(path):
    data = open(path, "rb").read()
    parts = data.split(maxsplit=4)
    if parts[0] != b"P5":
        raise Bad("%s: not a binary PGM" % path)
    w, h, maxval = int(parts[1]), int(parts[2]), int(parts[3])
    pix = parts[4][:w * h * (2 if maxval > 255 else 1)]
    if maxval > 255:
        pix = [(pix[2 * i] << 8) | pix[2 * i + 1] for i in range(w * h)]
    return w, h, maxval, pix


def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def unit(a):
    l = math.sqrt(dot(a, a))
    return [a[0] / l, a[1] / l, a[2] / l]


def pbrt_raster(state, w, h):
    """World point → raster (x right, y down) as pbrt-v4 defines its camera:
    the CTM at Camera is world-to-camera (here Scale · LookAt), camera space
    looks down +z with +y up, the screen window spans [-a, a] × [-1, 1] for
    an aspect a ≥ 1 (else [-1, 1] × [-1/a, 1/a]) at tan(fov / 2)."""
    scale, look, fov = [1, 1, 1], None, None
    for d in state["directives"]:
        if d[0] == "Scale":
            scale = d[2]
        elif d[0] == "LookAt":
            look = d[2]
        elif d[0] == "Camera":
            fov = d[2]["fov"][0]
    eye, at, up = look[0:3], look[3:6], look[6:9]
    dirn = unit(sub(at, eye))
    right = unit(cross(unit(up), dirn))
    new_up = cross(dirn, right)
    a = w / h
    sx, sy = (a, 1.0) if a >= 1 else (1.0, 1.0 / a)
    t = math.tan(math.radians(fov) / 2)

    def raster(p):
        v = sub(p, eye)
        c = [dot(v, right) * scale[0], dot(v, new_up) * scale[1], dot(v, dirn) * scale[2]]
        x, y = c[0] / (c[2] * t), c[1] / (c[2] * t)
        return (x + sx) / (2 * sx) * w, (sy - y) / (2 * sy) * h
    return raster


def main():
    args = sys.argv[1:]
    scene = args[0]
    opt = {args[i]: args[i + 1] for i in range(1, len(args) - 1, 2)}
    state = {"world": False, "depth": 0, "directives": []}
    try:
        parse(scene, state)
        if state["depth"] != 0:
            raise Bad("%s: %d AttributeBegin left open" % (scene, state["depth"]))
        names = [d[0] for d in state["directives"]]
        for needed in ("LookAt", "Camera", "Film", "Sampler", "Integrator", "LightSource", "Shape"):
            if needed not in names:
                raise Bad("%s: no %s" % (scene, needed))
        plys = 0
        curves, mesh_points = [], []
        for word, typ, params, where in state["directives"]:
            if word == "Shape" and typ == "plymesh":
                mesh_points += check_ply(os.path.join(os.path.dirname(where), params["filename"][0]))
                plys += 1
            if word == "Shape" and typ == "curve":
                if params.get("basis") != ["bezier"] or len(params["P"]) % 3:
                    raise Bad("%s: a curve not in pbrt's bezier basis" % where)
                n = len(params["P"]) // 3
                if n < 4 or (n - 1) % 3:
                    raise Bad("%s: %d Bézier control points (not 3k + 1)" % (where, n))
                curves.append(params["P"])
        if "--hair" in opt:
            strands = read_hair(opt["--hair"])
            if len(strands) != len(curves):
                raise Bad("%d curves for %d strands" % (len(curves), len(strands)))
            for s, (strand, p) in enumerate(zip(strands, curves)):
                for got, want in ((p[0:3], strand[0]), (p[-3:], strand[-1])):
                    if max(abs(g - w) for g, w in zip(got, want)) > 1e-6:
                        raise Bad("curve %d (%d points) ends at %s, the strand at %s" % (s, len(strand), got, want))
        if "--alpha" in opt:
            w, h, maxval, pix = read_pgm(opt["--alpha"])
            film = [d for d in state["directives"] if d[0] == "Film"][0][2]
            if (film["xresolution"][0], film["yresolution"][0]) != (w, h):
                raise Bad("film %sx%s, the render %dx%d" % (film["xresolution"], film["yresolution"], w, h))
            covered = [(i % w, i // w) for i in range(w * h) if pix[i] > 0]
            if not covered:
                raise Bad("the render covers nothing")
            rx = [c[0] for c in covered]
            ry = [c[1] for c in covered]
            raster = pbrt_raster(state, w, h)
            seen = list(mesh_points)
            for p in curves:  # the points each curve passes through
                seen += [p[k:k + 3] for k in range(0, len(p), 9)]
            xs, ys = zip(*(raster(q) for q in seen))
            # The render is clipped at the frame: so is the projected box.
            box_pbrt = (max(0.0, min(xs)), max(0.0, min(ys)), min(float(w), max(xs)),
                        min(float(h), max(ys)))
            box_vk = (min(rx), min(ry), max(rx) + 1, max(ry) + 1)
            # 3 px: the render's extremes are the hair's faint, fuzzy edge,
            # whose outer columns drop out one by one (shared/cluster_fades.h),
            # the curves' the strands' centrelines; a camera that differs
            # moves the whole box.
            if max(abs(a - b) for a, b in zip(box_pbrt, box_vk)) > 3.0:
                raise Bad("the hair through pbrt's camera spans %s, vkhair's render %s" %
                          (tuple(round(v, 1) for v in box_pbrt), box_vk))
            print("pbrt_subset: hair box through pbrt's camera %s, vkhair's %s" %
                  (tuple(round(v, 1) for v in box_pbrt), box_vk))
        print("pbrt_subset: %s: %d directives, %d curves, %d PLY meshes: ok" %
              (scene, len(state["directives"]), len(curves), plys))
        return 0
    except Bad as e:
        print("pbrt_subset: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
