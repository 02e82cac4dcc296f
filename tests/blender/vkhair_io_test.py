# The Blender add-on's round trip (tools/blender/vkhair_io.py), run headless:
#   blender -b --factory-startup --python tests/blender/vkhair_io_test.py -- MODEL.hair SCRATCH_DIR
# A .hair model in and out keeps every point within 1e-6 and every thickness;
# it lands upright in Blender's axes (glTF +Y is Blender +Z); a .data file
# imports with the radius given; particle hair exports; a malformed file is
# refused with its byte offset. Exits non-zero on the first failure.
import os
import sys

import bpy
import numpy

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tools", "blender"))
import vkhair_io  # noqa: E402

model, scratch = sys.argv[sys.argv.index("--") + 1:][:2]
failures = 0


def check(cond, what):
    global failures
    if not cond:
        failures += 1
        print(f"FAIL: {what}", flush=True)


src = vkhair_io.read_strands(model)
obj = vkhair_io.import_strands(model)
check(obj.type == "CURVES", f"imported as {obj.type}")
check(len(obj.data.curves) == len(src.counts), "strand count")
# Upright: the model's +Y (up in glTF) is Blender's +Z.
pos = numpy.empty(len(obj.data.points) * 3, numpy.float32)
obj.data.attributes["position"].data.foreach_get("vector", pos)
pos = pos.reshape(-1, 3)
check(numpy.allclose(pos[:, 2], src.points[:, 1]) and numpy.allclose(pos[:, 1], -src.points[:, 2]),
      "glTF +Y up lands on Blender +Z up")
out = os.path.join(scratch, "roundtrip.hair")
vkhair_io.export_strands(obj, out)
back = vkhair_io.read_strands(out)
check((back.counts == src.counts).all(), "counts after the round trip")
err = float(numpy.abs(back.points - src.points).max()) if len(src.points) else 0.0
check(err <= 1e-6, f"points moved by {err} (at most 1e-6)")
terr = float(numpy.abs(back.thickness - src.thickness).max())
check(terr <= 1e-9, f"thickness changed by {terr}")
print(f"round trip: {len(src.counts)} strands, {len(src.points)} points, largest move {err:.3g}", flush=True)

# .data: no widths in the file; the radius given.
data = os.path.join(scratch, "lock.data")
with open(data, "wb") as f:
    import struct
    f.write(struct.pack("<i", 2) + struct.pack("<i", 3) + numpy.arange(9, dtype="<f4").tobytes()
            + struct.pack("<i", 0) )
d = vkhair_io.import_strands(data, radius=1e-3)
rad = numpy.empty(len(d.data.points), numpy.float32)
d.data.attributes["radius"].data.foreach_get("value", rad)
check(len(d.data.curves) == 1 and numpy.allclose(rad, 1e-3), ".data strands and radius")

# Particle hair on a mesh exports as strands.
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.1)
sphere = bpy.context.active_object
bpy.ops.object.particle_system_add()
ps = sphere.particle_systems[0].settings
ps.type, ps.count, ps.hair_length = "HAIR", 50, 0.05
bpy.context.view_layer.update()
n = vkhair_io.export_strands(sphere, os.path.join(scratch, "particles.hair"))
ph = vkhair_io.read_strands(os.path.join(scratch, "particles.hair"))
check(n == 50 and len(ph.counts) == 50, f"particle hair: {n} strands")
check(float(ph.points[:, 1].max()) > 0.09, "particle hair upright in glTF axes")

# Malformed: truncated after the header.
bad = os.path.join(scratch, "trunc.hair")
with open(model, "rb") as f, open(bad, "wb") as g:
    g.write(f.read(300))
try:
    vkhair_io.read_strands(bad)
    check(False, "a truncated file was read")
except ValueError as e:
    check("byte" in str(e) and "truncated" in str(e), f"truncated file's error: {e}")

print("vkhair_io: %s" % ("all passed" if failures == 0 else f"{failures} failed"), flush=True)
sys.exit(1 if failures else 0)
