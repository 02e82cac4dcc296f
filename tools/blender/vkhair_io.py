# vkhair strand files in Blender: File > Import and File > Export "vkhair strands".
#
# Imports a cyHair .hair or USC-HairSalon .data file as a Curves (hair) object
# and exports the selected Curves object, or the hair particle systems of the
# selected mesh, as .hair — the files `vkhair render MODEL.hair`, `vkhair fit`
# and a scene's `strands` node read, and `vkhair export --hair` writes.
#
# Axes: vkhair's files are in glTF's axes (+Y up, the face towards +Z,
# metres); Blender's are +Z up. `axes="GLTF"` (the default) converts both
# ways — glTF (x, y, z) is Blender (x, −z, y) — so a model lands upright and
# goes back where it was; `axes="NATIVE"` leaves the numbers as they are.
# Widths: .hair thickness is a diameter, Blender's radius half of it; .data
# has none (`radius` on import, default 50 µm).
#
# Install: Edit > Preferences > Add-ons > Install… and pick this file, or
# headless (no install):
#   blender -b --python tools/blender/vkhair_io.py -- --import groom.hair --export out.hair
# and from Python:
#   import vkhair_io; obj = vkhair_io.import_strands("groom.hair"); vkhair_io.export_strands(obj, "out.hair")
#
# The readers follow interchange/strand_files.h: every count is checked
# against the file's length before anything is allocated, and a malformed
# file raises ValueError naming the byte offset.

bl_info = {
    "name": "vkhair strands (.hair, .data)",
    "author": "vkhair",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import/Export > vkhair strands",
    "description": "cyHair .hair and USC-HairSalon .data strands in and out as Curves",
    "category": "Import-Export",
}

import os
import struct
import sys

import bpy
import numpy

HAIR_HEADER = 128
BIT_SEGMENTS, BIT_POINTS, BIT_THICKNESS, BIT_TRANSPARENCY, BIT_COLOR = 1, 2, 4, 8, 16


class Strands:
    """counts: points a strand; points: (n, 3) float32 in the file's axes;
    thickness: (n,) diameters or None; color: (r, g, b) or None."""

    def __init__(self, counts, points, thickness=None, color=None, info=""):
        self.counts = numpy.asarray(counts, numpy.int64)
        self.points = numpy.asarray(points, numpy.float32).reshape(-1, 3)
        self.thickness = None if thickness is None else numpy.asarray(thickness, numpy.float32)
        self.color = color
        self.info = info


def _need(data, offset, size, path, what):
    if offset + size > len(data):
        raise ValueError(f"{path}: byte {offset}: truncated ({what}: {size} bytes, {len(data) - offset} left)")


def read_hair(path):
    data = open(path, "rb").read()
    _need(data, 0, HAIR_HEADER, path, "header")
    magic, strands, points, flags = struct.unpack_from("<4sIII", data, 0)
    if magic != b"HAIR":
        raise ValueError(f"{path}: byte 0: not a cyHair file (no 'HAIR')")
    if flags & ~31:
        raise ValueError(f"{path}: byte 12: unknown flag bits {flags & ~31:#x}")
    default_segments, default_thickness, _transparency = struct.unpack_from("<Iff", data, 16)
    color = struct.unpack_from("<3f", data, 28)
    info = data[40:128].split(b"\0")[0].decode("utf-8", "replace")
    at = HAIR_HEADER
    if flags & BIT_SEGMENTS:
        _need(data, at, 2 * strands, path, "segments")
        counts = numpy.frombuffer(data, "<u2", strands, at).astype(numpy.int64) + 1
        at += 2 * strands
    else:
        counts = numpy.full(strands, default_segments + 1, numpy.int64)
    if int(counts.sum()) != points:
        raise ValueError(f"{path}: byte 8: {points} points, but the strands have {int(counts.sum())}")
    if not flags & BIT_POINTS:
        raise ValueError(f"{path}: byte 12: no points array")
    _need(data, at, 12 * points, path, "points")
    pts = numpy.frombuffer(data, "<f4", 3 * points, at).reshape(points, 3)
    at += 12 * points
    thickness = None
    if flags & BIT_THICKNESS:
        _need(data, at, 4 * points, path, "thickness")
        thickness = numpy.frombuffer(data, "<f4", points, at)
        at += 4 * points
    else:
        thickness = numpy.full(points, default_thickness, numpy.float32)
    if flags & BIT_TRANSPARENCY:
        _need(data, at, 4 * points, path, "transparency")
        at += 4 * points
    if flags & BIT_COLOR:
        _need(data, at, 12 * points, path, "colour")
        color = tuple(numpy.frombuffer(data, "<f4", 3 * points, at).reshape(points, 3).mean(0))
        at += 12 * points
    if at != len(data):
        raise ValueError(f"{path}: byte {at}: {len(data) - at} trailing bytes")
    if not numpy.isfinite(pts).all():
        raise ValueError(f"{path}: a point is not finite")
    return Strands(counts, pts, thickness, color, info)


def read_data(path):
    data = open(path, "rb").read()
    _need(data, 0, 4, path, "strand count")
    (strands,) = struct.unpack_from("<i", data, 0)
    if strands < 0 or 4 * strands > len(data):
        raise ValueError(f"{path}: byte 0: {strands} strands cannot fit {len(data)} bytes")
    at, counts, chunks = 4, [], []
    for _ in range(strands):
        _need(data, at, 4, path, "point count")
        (n,) = struct.unpack_from("<i", data, at)
        if n < 0:
            raise ValueError(f"{path}: byte {at}: negative point count {n}")
        at += 4
        _need(data, at, 12 * n, path, "points")
        if n > 0:
            counts.append(n)
            chunks.append(numpy.frombuffer(data, "<f4", 3 * n, at).reshape(n, 3))
        at += 12 * n
    if at != len(data):
        raise ValueError(f"{path}: byte {at}: {len(data) - at} trailing bytes")
    pts = numpy.concatenate(chunks) if chunks else numpy.zeros((0, 3), numpy.float32)
    if not numpy.isfinite(pts).all():
        raise ValueError(f"{path}: a point is not finite")
    return Strands(counts, pts)


def read_strands(path):
    ext = os.path.splitext(path)[1]
    if ext == ".hair":
        return read_hair(path)
    if ext == ".data":
        return read_data(path)
    raise ValueError(f"{path}: unknown strand file type '{ext}' (.hair or .data)")


def write_hair(path, s, info="Blender vkhair_io.py"):
    n = len(s.points)
    if len(s.counts) == 0 or (s.counts < 1).any() or (s.counts > 65536).any():
        raise ValueError(f"{path}: every strand needs 1 to 65536 points")
    thickness = s.thickness if s.thickness is not None else numpy.full(n, 1e-4, numpy.float32)
    color = s.color or (0.32, 0.19, 0.09)
    head = struct.pack("<4sIII", b"HAIR", len(s.counts), n, BIT_SEGMENTS | BIT_POINTS | BIT_THICKNESS)
    head += struct.pack("<Iff3f", 0, float(numpy.mean(thickness)) if n else 1e-4, 0.0, *color)
    head += info.encode()[:88].ljust(88, b"\0")
    body = (s.counts - 1).astype("<u2").tobytes() + s.points.astype("<f4").tobytes()
    body += thickness.astype("<f4").tobytes()
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:  # atomic: a failed write leaves no partial file
        f.write(head + body)
    os.replace(tmp, path)


def gltf_to_blender(p):
    return numpy.stack([p[:, 0], -p[:, 2], p[:, 1]], 1)


def blender_to_gltf(p):
    return numpy.stack([p[:, 0], p[:, 2], -p[:, 1]], 1)


def import_strands(path, axes="GLTF", radius=5e-5, name=None):
    """A Curves object holding the file's strands (its radius attribute half
    the thickness), linked to the scene's collection; returns it."""
    s = read_strands(path)
    if len(s.counts) == 0:
        raise ValueError(f"{path}: no strands")
    pts = gltf_to_blender(s.points) if axes == "GLTF" else s.points
    # Blender 3.4's Python cannot size a Curves data-block: build a legacy
    # poly curve of the right sizes, convert it, then set every position and
    # radius in one call each.
    cu = bpy.data.curves.new(name or os.path.splitext(os.path.basename(path))[0], "CURVE")
    cu.dimensions = "3D"
    for n in s.counts:
        sp = cu.splines.new("POLY")
        sp.points.add(int(n) - 1)
    obj = bpy.data.objects.new(cu.name, cu)
    bpy.context.scene.collection.objects.link(obj)
    for o in bpy.context.selected_objects:
        o.select_set(False)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.convert(target="CURVES")
    obj = bpy.context.view_layer.objects.active
    d = obj.data
    d.attributes["position"].data.foreach_set("vector", pts.astype(numpy.float32).ravel())
    r = (0.5 * s.thickness) if s.thickness is not None else numpy.full(len(pts), radius, numpy.float32)
    if "radius" not in d.attributes:
        d.attributes.new("radius", "FLOAT", "POINT")
    d.attributes["radius"].data.foreach_set("value", r.astype(numpy.float32))
    d.update_tag()
    return obj


def _curves_strands(obj, axes):
    d = obj.data
    n = len(d.points)
    pos = numpy.empty(n * 3, numpy.float32)
    d.attributes["position"].data.foreach_get("vector", pos)
    pos = pos.reshape(n, 3).astype(numpy.float64)
    m = numpy.array(obj.matrix_world, numpy.float64)
    pos = pos @ m[:3, :3].T + m[:3, 3]
    off = numpy.empty(len(d.curves) + 1, numpy.int32)
    d.curve_offset_data.foreach_get("value", off)
    rad = numpy.full(n, 5e-5, numpy.float32)
    if "radius" in d.attributes:
        d.attributes["radius"].data.foreach_get("value", rad)
    pts = blender_to_gltf(pos) if axes == "GLTF" else pos
    return Strands(numpy.diff(off), pts.astype(numpy.float32), (2.0 * rad).astype(numpy.float32))


def export_strands(obj, path, axes="GLTF"):
    """Writes a Curves object, or a mesh's hair particle systems (converted
    to Curves, then removed), as .hair; returns the strand count."""
    if obj.type == "CURVES":
        s = _curves_strands(obj, axes)
    elif obj.type == "MESH" and any(p.settings.type == "HAIR" for p in obj.particle_systems):
        for o in bpy.context.selected_objects:
            o.select_set(False)
        bpy.context.view_layer.objects.active = obj
        obj.select_set(True)
        before = set(bpy.data.objects)
        bpy.ops.curves.convert_from_particle_system()
        made = [o for o in bpy.data.objects if o not in before]
        try:
            s = _curves_strands(made[0], axes)
        finally:
            for o in made:
                bpy.data.objects.remove(o)
    else:
        raise ValueError(f"{obj.name}: neither a Curves object nor a mesh with hair particles")
    write_hair(path, s, f"Blender {bpy.app.version_string} vkhair_io.py, {len(s.counts)} strands")
    return len(s.counts)


# ---- the add-on's operators

from bpy.props import EnumProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

AXES = (("GLTF", "glTF (+Y up)", "vkhair's axes: converted to and from Blender's +Z up"),
        ("NATIVE", "As stored", "numbers as they are in the file"))


class ImportVkhairStrands(bpy.types.Operator, ImportHelper):
    """Import a cyHair .hair or USC-HairSalon .data strand file as a Curves object"""
    bl_idname = "import_curves.vkhair_strands"
    bl_label = "Import vkhair strands"
    filter_glob: StringProperty(default="*.hair;*.data", options={"HIDDEN"})
    axes: EnumProperty(name="Axes", items=AXES, default="GLTF")
    radius: FloatProperty(name="Radius (.data)", default=5e-5, min=1e-9, description="strands without widths")

    def execute(self, context):
        try:
            obj = import_strands(self.filepath, self.axes, self.radius)
        except (OSError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{len(obj.data.curves)} strands from {self.filepath}")
        return {"FINISHED"}


class ExportVkhairStrands(bpy.types.Operator, ExportHelper):
    """Export the active Curves object, or a mesh's hair particles, as cyHair .hair"""
    bl_idname = "export_curves.vkhair_strands"
    bl_label = "Export vkhair strands"
    filename_ext = ".hair"
    filter_glob: StringProperty(default="*.hair", options={"HIDDEN"})
    axes: EnumProperty(name="Axes", items=AXES, default="GLTF")

    def execute(self, context):
        obj = context.active_object
        if obj is None:
            self.report({"ERROR"}, "select a Curves object or a mesh with hair particles")
            return {"CANCELLED"}
        try:
            n = export_strands(obj, self.filepath, self.axes)
        except (OSError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{n} strands to {self.filepath}")
        return {"FINISHED"}


def _menu_import(self, context):
    self.layout.operator(ImportVkhairStrands.bl_idname, text="vkhair strands (.hair, .data)")


def _menu_export(self, context):
    self.layout.operator(ExportVkhairStrands.bl_idname, text="vkhair strands (.hair)")


def register():
    bpy.utils.register_class(ImportVkhairStrands)
    bpy.utils.register_class(ExportVkhairStrands)
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)
    bpy.types.TOPBAR_MT_file_export.append(_menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
    bpy.types.TOPBAR_MT_file_export.remove(_menu_export)
    bpy.utils.unregister_class(ExportVkhairStrands)
    bpy.utils.unregister_class(ImportVkhairStrands)


# ---- headless: blender -b --python vkhair_io.py -- --import IN [--export OUT] [--axes GLTF|NATIVE]

def _main(argv):
    import argparse
    ap = argparse.ArgumentParser(prog="vkhair_io.py", description="vkhair strands in and out of Blender")
    ap.add_argument("--import", dest="inp", metavar="IN.hair|IN.data", help="a strand file to import")
    ap.add_argument("--export", metavar="OUT.hair", help="write the imported (or active) object back out")
    ap.add_argument("--axes", choices=["GLTF", "NATIVE"], default="GLTF")
    ap.add_argument("--radius", type=float, default=5e-5, help=".data strands' radius")
    a = ap.parse_args(argv)
    try:
        obj = import_strands(a.inp, a.axes, a.radius) if a.inp else bpy.context.active_object
        if a.inp:
            print(f"vkhair_io: imported {len(obj.data.curves)} strands, {len(obj.data.points)} points from {a.inp}")
        if a.export:
            if obj is None:
                raise ValueError("nothing to export: give --import, or open a file with a Curves object active")
            n = export_strands(obj, a.export, a.axes)
            print(f"vkhair_io: wrote {n} strands to {a.export}")
    except (OSError, ValueError) as e:
        print(f"vkhair_io: {e}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    if "--" in sys.argv:
        _main(sys.argv[sys.argv.index("--") + 1:])
    else:
        register()
