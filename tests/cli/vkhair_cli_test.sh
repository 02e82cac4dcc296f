#!/usr/bin/env bash
# vkhair command line: a render works (PNG and EXR, validation clean), and a
# missing, malformed or corrupt .fzt or a bad flag fails with a clear message,
# a non-zero exit and no output file.
# Usage: vkhair_cli_test.sh VKHAIR FZT_BAKE
set -u
vkhair=$1
bake=$2
source "$(dirname "$0")/lib.sh"
expect_fail() { expect_fail_with "$vkhair" "$@"; }

"$bake" --preset wavy --resolution 24 -o "$tmp/w.fzt" -q
if "$vkhair" render --help | grep -q -- "--node-pool-mib"; then ok; else bad "render --help"; fi
if "$vkhair" bench --help | grep -q -- "--repeat"; then ok; else bad "bench --help"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/w.png" --size 64x48 --validate --json >"$tmp/j" &&
   grep -q '"buckets"' "$tmp/j" && [ -s "$tmp/w.png" ]; then ok; else bad "render png"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/w.exr" --size 32x32 --validate && [ -s "$tmp/w.exr" ]; then ok; else bad "render exr"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/s.png" --size 32x32 --stats --validate | grep -q "fragments"; then ok; else bad "--stats"; fi

expect_fail missing "no such file" render --fzt "$tmp/none.fzt" -o "$tmp/out/x.png"
printf 'this is not a fuzzy texture, only some text long enough for a header to be read ....' >"$tmp/junk.fzt"
expect_fail malformed "bad magic" render --fzt "$tmp/junk.fzt" -o "$tmp/out/x.png"
head -c 2000 "$tmp/w.fzt" >"$tmp/trunc.fzt"
expect_fail truncated "truncated" render --fzt "$tmp/trunc.fzt" -o "$tmp/out/x.png"
cp "$tmp/w.fzt" "$tmp/corrupt.fzt"
size=$(stat -c %s "$tmp/corrupt.fzt")
printf '\x55' | dd of="$tmp/corrupt.fzt" bs=1 seek=$((size - 100)) conv=notrunc status=none
expect_fail corrupt "checksum mismatch" render --fzt "$tmp/corrupt.fzt" -o "$tmp/out/x.png"
expect_fail size "--size" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 0x10
expect_fail ext "unsupported image type" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.bmp" --size 16x16
expect_fail light "--light" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --light spot:1,2,3
expect_fail eye "--eye" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --eye 1,2
expect_fail device "no Vulkan device matches" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --device nosuchgpu

# Scenes: one renders; broken ones fail with file:line:col and leave nothing.
scenes=$(cd "$(dirname "$0")/../../scenes" && pwd)
# --version names the version and the device; bad usage exits 2, bad input 1.
if "$vkhair" --version | grep -q '^vkhair [0-9]' && "$vkhair" --version | grep -q 'Vulkan device'; then ok; else bad "--version"; fi
# ... and the revision the build was made from, even after later commits
# (CMake configures again when HEAD moves); outside a git checkout, unknown.
if rev=$(git -C "$scenes/.." rev-parse --short HEAD 2>/dev/null); then
  if "$vkhair" --version | grep -q "(git $rev)"; then ok; else bad "--version names $("$vkhair" --version | head -1), HEAD is $rev"; fi
fi
"$vkhair" render --no-such-flag >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "usage error exits 2"
"$vkhair" render "$tmp/none.json" -o "$tmp/x.png" >/dev/null 2>&1; [ $? -eq 1 ] && ok || bad "bad input exits 1"
# Bad usage — a flag's value that does not parse, nothing asked for, flags
# that cannot go together — exits 2 and says what was wrong (README).
expect_usage() { # NAME NEEDLE ARGS...
  local name=$1 needle=$2
  shift 2
  "$vkhair" "$@" >/dev/null 2>"$tmp/uerr"
  local rc=$?
  if [ $rc -eq 2 ] && grep -qF -- "$needle" "$tmp/uerr"; then ok; else bad "$name: exit $rc, $(cat "$tmp/uerr")"; fi
}
# Help names what each value is (FILE, WxH, X,Y,Z, R,G,B), never CLI11's TEXT.
for c in render bench view export fit drape devices; do
  "$vkhair" $c --help >"$tmp/help.$c" || bad "$c --help"
  if grep -q TEXT "$tmp/help.$c"; then bad "$c --help says TEXT: $(grep TEXT "$tmp/help.$c")"; else ok; fi
done
if grep -q -- "-o,--output FILE REQUIRED" "$tmp/help.render" && grep -q -- "--size WxH=512x512" "$tmp/help.render" &&
   grep -q -- "--target X,Y,Z=0,0,0" "$tmp/help.render" && grep -q -- "--hair-color R,G,B " "$tmp/help.render" &&
   grep -q -- "--shadows {on,off}=on" "$tmp/help.render" && grep -q -- "--antialias UINT in \[1, 4\]=2" "$tmp/help.render" &&
   grep -q -- "--up {y,z}=y" "$tmp/help.export"; then ok
else bad "help placeholders: $(grep -E 'output|size|target|hair-color|shadows|antialias' "$tmp/help.render")"; fi
# Every command that reports progress takes -q (drape's was declared but
# never registered).
for c in render export fit drape; do
  if grep -q -- "-q,--quiet" "$tmp/help.$c"; then ok; else bad "$c has no -q,--quiet"; fi
done
# A shading flag out of its range is bad usage (a negative value once meant
# "not given" and was ignored without a word).
expect_usage ambient-negative "--ambient: Value -1 not in range" render --fzt "$tmp/w.fzt" -o "$tmp/x.png" --ambient -1
expect_usage size "--size: expected WxH" render --fzt "$tmp/w.fzt" -o "$tmp/x.png" --size 512
expect_usage colour "--hair-color: 'red'" render --fzt "$tmp/w.fzt" -o "$tmp/x.png" --hair-color red
expect_usage no-output "--output is required" render --fzt "$tmp/w.fzt"
# A mistyped flag is bad usage, and the nearest flag of that command is named.
expect_usage typo-size "--sise: did you mean --size?" render --fzt "$tmp/w.fzt" -o "$tmp/x.png" --sise 64x64
expect_usage typo-vdb "--vdb-resolutoin: did you mean --vdb-resolution?" export "$scenes/fig7_6.json" --vdb "$tmp/x.vdb" --vdb-resolutoin 16
expect_usage no-content "one of them" render -o "$tmp/x.png"
expect_usage export-nothing-2 "nothing to do" export "$scenes/fig7_6.json"
expect_usage fit-ext-2 "must be a .json" fit "$tmp/none.hair" -o "$tmp/x.png"
if "$vkhair" render "$scenes/fig7_6.json" -o "$tmp/scene.png" --size 64x64 --validate && [ -s "$tmp/scene.png" ]; then ok; else bad "scene render"; fi
# Orbit flags move the scene's camera and keep what they do not name: naming
# the scene's own azimuth and elevation changes nothing.
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/own.png" --size 64x64 --validate
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/same.png" --size 64x64 --azimuth 0 --elevation 10 --validate
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/turned.png" --size 64x64 --azimuth 90 --validate
if cmp -s "$tmp/own.png" "$tmp/same.png" && ! cmp -s "$tmp/own.png" "$tmp/turned.png"; then ok; else bad "orbit flags on a scene"; fi
# Shading flags override a scene's materials: a green --hair-color makes the
# hair green (the scene's is brown), and naming the scene's own values changes nothing.
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/green.exr" --size 64x64 --hair-color 0,1,0 --validate
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/own.exr" --size 64x64 --validate
# Mean green minus mean red of an image.
green_minus_red() { oiiotool "$1" --printstats | awk '/Stats Avg/ {print $4 - $3}'; }
if awk -v g="$(green_minus_red "$tmp/green.exr")" -v o="$(green_minus_red "$tmp/own.exr")" \
     'BEGIN { exit !(g > 0 && o < 0) }'; then ok; else bad "--hair-color on a scene"; fi
# Close-ups: fig7_6's lock (cells 0.3 pixels across at 64²) is drawn as its
# texture's strands when the bound is below that, and says so; at 0 it stays
# a volume, silently, and the two frames differ.
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/close.png" --size 64x64 --cluster-strand-pixels 0.1 --validate 2>"$tmp/close.err"
"$vkhair" render "$scenes/fig7_6.json" -o "$tmp/volume.png" --size 64x64 --cluster-strand-pixels 0 --validate 2>"$tmp/volume.err"
if grep -q "1 cluster seen close up (texture cells up to 0.3 pixels) drawn as 696 strands" "$tmp/close.err" &&
   ! grep -q "close up" "$tmp/volume.err" && ! cmp -s "$tmp/close.png" "$tmp/volume.png"; then ok; else bad "--cluster-strand-pixels"; cat "$tmp/close.err"; fi
# A scene's own bound (image.clusterStrandPixels) holds unless the flag is given.
sed 's/"background": \[0.18, 0.18, 0.2, 1\]/&, "clusterStrandPixels": 0.1/' "$scenes/fig7_6.json" >"$tmp/close_scene.json"
"$vkhair" render "$tmp/close_scene.json" -o "$tmp/close2.png" --size 64x64 --validate 2>"$tmp/close2.err"
"$vkhair" render "$tmp/close_scene.json" -o "$tmp/close3.png" --size 64x64 --cluster-strand-pixels 2 --validate 2>"$tmp/close3.err"
if grep -q "drawn as 696 strands (--cluster-strand-pixels 0.1)" "$tmp/close2.err" && ! grep -q "close up" "$tmp/close3.err" &&
   cmp -s "$tmp/close2.png" "$tmp/close.png"; then ok; else bad "image.clusterStrandPixels"; cat "$tmp/close2.err" "$tmp/close3.err"; fi
expect_fail nan--cluster-strand-pixels "--cluster-strand-pixels: must be a finite number" render "$scenes/fig7_6.json" -o "$tmp/out/x.png" --cluster-strand-pixels nan
printf '{\n  "format": "vkhair-scene",\n  "nodes": [\n    {"clusters": [{"points": [[0, 0, 0]]}]}\n  ]\n}\n' >"$tmp/bad_scene.json"
expect_fail scene-points "bad_scene.json:4:" render "$tmp/bad_scene.json" -o "$tmp/out/x.png"
# The grow, shading and shadow fields refuse bad values with their position
# (line 5 holds the field; errors found while growing name the rule, line 4),
# exit non-zero and write nothing.
head="$scenes/assets/head/head.glb"
bad_grow() { # NAME NEEDLE GROW-FIELDS [ATTRIBUTES]
  printf '{"format": "vkhair-scene", "textures": {"t": {"recipe": {"resolution": 16}}},\n "attributes": {"texture": "t"%s},\n "nodes": [{"name": "head", "mesh": {"file": "%s"},\n  "grow": {"from": {"mesh": "head", "material": "scalp"},\n   %s}}]}\n' \
    "${4:-}" "$head" "$3" >"$tmp/$1.json"
  expect_fail "$1" "$2" render "$tmp/$1.json" -o "$tmp/out/x.png"
}
bad_grow grow-flatten "grow-flatten.json:5:" '"flatten": 0.5'
bad_grow grow-wrap "grow-wrap.json:5:" '"wrap": 2'
bad_grow grow-tie "grow-tie.json:5:" '"tie": {"radius": 0.02}'
bad_grow grow-tie-style "grow-tie-style.json:5:" '"tie": {"point": [0, 0.7, -0.1], "style": "bun"}'
bad_grow grow-within "grow-within.json:4:" '"within": {"min": [5, 5, 5], "max": [6, 6, 6]}'
bad_grow grow-parting "grow-parting.json:4:" '"parting": {"normal": [1, 0, 0], "point": [5, 0, 0], "roots": true}'
bad_grow grow-comb "grow-comb.json:5:" '"parting": {"normal": [0, 0, 0]}'
bad_grow shading-model "shading-model.json:2:" '"count": 3' ', "model": "marschner"'
printf '{"format": "vkhair-scene", "shadows": {"resolution": 4},\n "nodes": []}\n' >"$tmp/shadow-res.json"
expect_fail shadow-res "shadow-res.json:1:" render "$tmp/shadow-res.json" -o "$tmp/out/x.png"
expect_fail light-flag "--light" render "$scenes/fig7_6.json" -o "$tmp/out/x.png" --light dir:0,0,0:noshadow
printf '{"format": "vkhair-scene", "nodes": [{"mesh": {"file": "nowhere.glb"}}]}' >"$tmp/missing_asset.json"
expect_fail scene-asset "mesh file 'nowhere.glb' not found" render "$tmp/missing_asset.json" -o "$tmp/out/x.png"
printf '{"format": "vkhair-scene", "nodes": [{"name": "x"}]}' >"$tmp/empty.json"
expect_fail scene-empty "no hair (clusters" render "$tmp/empty.json" -o "$tmp/out/x.png"
expect_fail scene-missing "no such file" render "$tmp/none.json" -o "$tmp/out/x.png"
expect_usage both "one of them" render "$scenes/fig7_6.json" --fzt "$tmp/w.fzt" -o "$tmp/out/x.png"

# Numbers that are not numbers, and an up vector that cannot orient the view.
for flag in --azimuth --kd --slice-spacing --density-scale; do
  expect_fail "nan$flag" "$flag: must be a finite number" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 16x16 $flag nan
done
expect_fail inf "--elevation: must be a finite number" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 16x16 --elevation inf
expect_fail up-zero "--up: must not be zero" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 16x16 --up 0,0,0
expect_fail up-parallel "along the view direction" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 16x16 --elevation 90
expect_fail resize "--resize-to: expected WxH" view --fzt "$tmp/w.fzt" --resize-to 10

# Scene values that would make no image, refused with their position; JSON
# too deep and integers past 64 bits, refused instead of aborting.
cp "$scenes/fig7_6.json" "$tmp/base.json"
scene_with() { # NAME JSON-PYTHON-EDIT
  python3 - "$tmp/base.json" "$tmp/$1.json" "$2" <<'PY'
import json, sys
text = "".join(l for l in open(sys.argv[1]) if not l.lstrip().startswith("//"))
s = json.loads(text); exec(sys.argv[3]); json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
}
scene_with up-zero 's["camera"] = {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 0, 0]}'
expect_fail scene-up-zero "up-zero.json:" render "$tmp/up-zero.json" -o "$tmp/out/x.png"
scene_with up-along 's["camera"] = {"eye": [0, 3, 0], "target": [0, 0, 0], "up": [0, 1, 0]}'
expect_fail scene-up-along "along the view direction" render "$tmp/up-along.json" -o "$tmp/out/x.png"
scene_with light-zero 's["lights"] = [{"type": "directional", "direction": [0, 0, 0]}]'
expect_fail scene-light-zero "direction': must not be zero" render "$tmp/light-zero.json" -o "$tmp/out/x.png"
scene_with xf-zero 's["nodes"][0]["transform"] = {"matrix": [0]*16}'
expect_fail scene-xf-zero "degenerate" render "$tmp/xf-zero.json" -o "$tmp/out/x.png"
python3 -c "print('{\"format\": \"vkhair-scene\", \"nodes\": ' + '[' * 5000 + ']' * 5000 + '}')" >"$tmp/deep.json"
expect_fail scene-deep "nested more than 256 levels" render "$tmp/deep.json" -o "$tmp/out/x.png"
printf '{"format": "vkhair-scene", "shadows": {"resolution": 18446744073709551615}, "nodes": []}' >"$tmp/bigint.json"
expect_fail scene-bigint "bigint.json:1:" render "$tmp/bigint.json" -o "$tmp/out/x.png"
# A frame larger than the device can hold is refused before anything is
# allocated, saying what fits (lavapipe: one storage binding ≤ 128 MiB).
expect_fail size-device "pixels fit" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 8192x8192 --shadows off --validate
# Asked for, an antialiasing level the device cannot hold is an error (left
# at its default it is lowered with a warning instead).
expect_fail size-antialias "(2048x2048 at --antialias 2)" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 4096x4096 --antialias 2 --shadows off
expect_fail antialias-range "--antialias" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 16x16 --antialias 9
scene_with aa-range 's["image"]["antialias"] = 7'
expect_fail scene-antialias "aa-range.json:" render "$tmp/aa-range.json" -o "$tmp/out/x.png"
scene_with offset-nan 's["attributes"] = {"textureOffset": "x"}'
expect_fail scene-texture-offset "textureOffset" render "$tmp/offset-nan.json" -o "$tmp/out/x.png"
# Drape rules (short hair): bad values refused with their position.
cp "$scenes/fig7_5.json" "$tmp/drape_base.json"
drape_with() { # NAME EDIT-OF-THE-DRAPE-RULE d
  python3 - "$tmp/drape_base.json" "$tmp/$1.json" "$2" "$scenes" <<'PY'
import json, os, sys
text = "".join(l for l in open(sys.argv[1]) if not l.lstrip().startswith("//"))
s = json.loads(text); d = s["nodes"][0]["drape"]
s["nodes"][0]["mesh"]["file"] = os.path.join(sys.argv[4], s["nodes"][0]["mesh"]["file"])
exec(sys.argv[3]); json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
}
drape_with drape-grid0 'd["grid"] = 0'
expect_fail drape-grid-zero "drape-grid0.json:" render "$tmp/drape-grid0.json" -o "$tmp/out/x.png"
drape_with drape-height 'd["height"] = -0.01'
expect_fail drape-height "field 'nodes[0].drape.height'" render "$tmp/drape-height.json" -o "$tmp/out/x.png"
drape_with drape-region 'd["from"] = {"mesh": "head", "material": "beard"}'
expect_fail drape-region "does not have" render "$tmp/drape-region.json" -o "$tmp/out/x.png"
drape_with drape-no-from 'del d["from"]'
expect_fail drape-no-from "needs 'from'" render "$tmp/drape-no-from.json" -o "$tmp/out/x.png"
# On the face, not the scalp; then grids that could never touch, refused at
# once or as soon as they have fallen past the head (issue #26: one took 245 s
# of steps before its error), and a drape over the work limit.
drape_with drape-miss 'd["centre"] = [0, 0.8, 0.15]; d["size"] = 0.02; d["grid"] = 8; d["steps"] = 200'
expect_fail drape-miss "no cell of the settled grid rests on 'scalp'" render "$tmp/drape-miss.json" -o "$tmp/out/x.png"
drape_with drape-beside 'd["centre"] = [3, 0.93, 0]; d["grid"] = 256; d["steps"] = 6000'
expect_fail drape-beside "dropped beside the mesh (x -0.18" render "$tmp/drape-beside.json" -o "$tmp/out/x.png"
drape_with drape-below 'd["centre"] = [0, -5, 0]'
expect_fail drape-below "below the mesh (its lowest point is at y = 0.55" render "$tmp/drape-below.json" -o "$tmp/out/x.png"
drape_with drape-past 'd["centre"] = [0.175, 0.93, 0.155]; d["size"] = 0.02; d["grid"] = 8; d["steps"] = 1000000'
expect_fail drape-past "fell past the mesh without touching it (69 steps)" render "$tmp/drape-past.json" -o "$tmp/out/x.png"
drape_with drape-work 'd["grid"] = 256; d["steps"] = 1000000'
expect_fail drape-work "asks for 256 × 256 × 1000000 × 10 = 655360000000 particle projections, over the limit of 4294967296; lower 'steps' or 'grid'" render "$tmp/drape-work.json" -o "$tmp/out/x.png"
# vkhair drape: the settled grid as JSON; a scene without a drape is an error
# that writes nothing.
if "$vkhair" drape "$scenes/fig7_5.json" --dump "$tmp/drape.json" >"$tmp/drape.out" &&
   python3 -c "import json,sys; j=json.load(open(sys.argv[1])); d=j['drapes'][0]; assert j['format']=='vkhair-drape' and len(d['particles'])==d['nx']*d['nz'] and d['cellsKept']>0" "$tmp/drape.json" &&
   grep -q "cells kept as hair" "$tmp/drape.out"; then ok; else bad "drape --dump: $(cat "$tmp/drape.out")"; fi
expect_fail drape-none "has no 'drape' rule" drape "$scenes/fig7_9.json" --dump "$tmp/out/d.json"
scene_with jitter-straight 's["textures"]["curly"]["recipe"]["seeds"] = [{"preset": "straight", "phaseJitter": 0.3}]'
expect_fail scene-phase-jitter "only the wavy and curly presets" render "$tmp/jitter-straight.json" -o "$tmp/out/x.png"
# Resource limits: an inline recipe bakes at most 256³ cells (a few bytes of
# scene must not take gigabytes), with the field's position.
scene_with recipe-huge 's["textures"]["curly"]["recipe"]["resolution"] = 512'
expect_fail recipe-huge "at most 256x256x256" render "$tmp/recipe-huge.json" -o "$tmp/out/x.png"
# Growing from a material of a sphere node says what to write instead.
python3 - "$scenes/fig7_7.json" "$tmp/sphere-material.json" <<'PY'
import json, sys
s = json.loads("".join(l for l in open(sys.argv[1]) if not l.lstrip().startswith("//")))
s["nodes"][0]["grow"]["from"] = {"mesh": s["nodes"][0]["name"], "material": "skin"}
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
expect_fail sphere-material "a sphere, which has no materials" render "$tmp/sphere-material.json" -o "$tmp/out/x.png"
# Extreme but valid numbers render and export: a radius of 1e-300 once made
# int(ceil(length / radius)) of 1e300, undefined behaviour that the sanitizer
# build (float-cast-overflow) reports as an error.
python3 - "$tmp/tiny-radius.json" <<'PY'
import json, sys
json.dump({"format": "vkhair-scene", "image": {"width": 32, "height": 32, "antialias": 1},
           "textures": {"t": {"recipe": {"resolution": 8, "seeds": [{"preset": "wavy"}]}}},
           "nodes": [{"clusters": [{"points": [[0, 0, 0], [0, 0.2, 0]], "radius": [1e-300, 0.03],
                                    "aspect": 1e-300, "attributes": {"texture": "t"}}]}]},
          open(sys.argv[1], "w"))
PY
if "$vkhair" render "$tmp/tiny-radius.json" -o "$tmp/tiny.png" -q 2>"$tmp/err" && [ -s "$tmp/tiny.png" ] &&
   "$vkhair" export "$tmp/tiny-radius.json" --hair "$tmp/tiny.hair" -q 2>>"$tmp/err"; then ok
else bad "tiny radius: $(cat "$tmp/err")"; fi
# vkhair export: strands as .hair (read back by fzt-bake --strands-from),
# .data and pbrt-v4 curves, the density as OpenVDB; nothing to do is an
# error, and a failed output leaves none of the others.
if "$vkhair" export "$scenes/fig7_6.json" --hair "$tmp/e.hair" --data "$tmp/e.data" --pbrt "$tmp/e.pbrt" --vdb "$tmp/e.vdb" --vdb-resolution 16 2>"$tmp/export.err" &&
   [ -s "$tmp/e.hair" ] && [ -s "$tmp/e.data" ] && [ -s "$tmp/e.vdb" ] && grep -q 'Shape "curve"' "$tmp/e.pbrt" &&
   "$bake" --strands-from "$tmp/e.hair" --lock-strands 0:50 --resolution 8 -o "$tmp/e.fzt" -q &&
   grep -q "strands, .* points from 1 clusters" "$tmp/export.err"; then ok; else bad "export: $(cat "$tmp/export.err")"; fi
expect_fail export-nothing "nothing to do" export "$scenes/fig7_6.json"
# --pbrt-scene: a whole pbrt-v4 scene, checked by a parser of the grammar's
# subset (pbrt is not in Debian) and by its camera: the hair and mesh pushed
# through pbrt's camera model cover the box vkhair's own render covers, in a
# portrait frame (pbrt's fov spans the shorter side) and a landscape one with
# the target off-centre (pbrt is left-handed: a missing flip mirrors it).
for shape in 96x128 128x96; do
  python3 - "$scenes/fig7_7.json" "$tmp/pbrt-$shape.json" "$shape" <<'PY'
import json, sys
s = json.loads("".join(l for l in open(sys.argv[1]) if not l.lstrip().startswith("//")))
w, h = map(int, sys.argv[3].split("x"))
s["image"].update(width=w, height=h, antialias=1)
s["camera"]["orbit"].update(target=[0.5, 0.3, 0], distance=4.5)
s["textures"]["curly"]["recipe"].update(resolution=16, roots={"poissonDistance": 0.08})
s["nodes"][0]["grow"]["count"] = 12
json.dump(s, open(sys.argv[2], "w"))
PY
  mkdir -p "$tmp/pbrt-$shape"
  if "$vkhair" export "$tmp/pbrt-$shape.json" --pbrt-scene "$tmp/pbrt-$shape/s.pbrt" --hair "$tmp/pbrt-$shape/s.hair" -q 2>"$tmp/err" &&
     [ -s "$tmp/pbrt-$shape/s-mesh-0.ply" ] && [ -s "$tmp/pbrt-$shape/s-hair.pbrt" ] &&
     "$vkhair" render "$tmp/pbrt-$shape.json" -o "$tmp/pbrt-$shape/v.png" --background transparent -q 2>>"$tmp/err" &&
     oiiotool "$tmp/pbrt-$shape/v.png" --ch A -d uint8 -o "$tmp/pbrt-$shape/a.pgm" 2>>"$tmp/err" &&
     python3 "$(dirname "$0")/pbrt_subset.py" "$tmp/pbrt-$shape/s.pbrt" --hair "$tmp/pbrt-$shape/s.hair" --alpha "$tmp/pbrt-$shape/a.pgm" >"$tmp/pbrt.out" 2>&1
  then ok; else bad "--pbrt-scene $shape: $(cat "$tmp/err" "$tmp/pbrt.out")"; fi
done
expect_usage pbrt-scene-name "x.txt: the name must end in .pbrt" export "$scenes/fig7_6.json" --pbrt-scene "$tmp/out/x.txt"
expect_fail pbrt-scene-folder "the folder" export "$scenes/fig7_6.json" --pbrt-scene "$tmp/nodir/x.pbrt"
# --up z writes Blender's axes: every point of the .hair at (x, -z, y) of
# where --up y (the default) put it.
if "$vkhair" export "$scenes/fig7_6.json" --hair "$tmp/ez.hair" --up z -q &&
   python3 - "$tmp/e.hair" "$tmp/ez.hair" <<'PY2'
import struct, sys
def points(path):
    b = open(path, "rb").read()
    n, npts, flags = struct.unpack_from("<III", b, 4)
    off = 128 + (2 * n if flags & 1 else 0)
    return [struct.unpack_from("<3f", b, off + 12 * i) for i in range(npts)]
y, z = points(sys.argv[1]), points(sys.argv[2])
assert len(y) == len(z) > 1000, (len(y), len(z))
for a, b in zip(y, z):
    assert (b[0], b[1], b[2]) == (a[0], -a[2], a[1]), (a, b)
PY2
then ok; else bad "export --up z"; fi
expect_usage export-up "--up: x not in {y,z}" export "$scenes/fig7_6.json" --hair "$tmp/out/e.hair" --up x
expect_fail export-partial "nodir/e.pbrt" export "$scenes/fig7_6.json" --hair "$tmp/out/e.hair" --pbrt "$tmp/nodir/e.pbrt"
# vkhair fit: the exported strands of fig7_6 back into a cluster scene that
# renders (validation clean), the same bytes twice, a strands scene beside
# it; bad models, outputs and flags refused with nothing written.
mkdir -p "$tmp/fit"
if "$vkhair" fit "$tmp/e.hair" -o "$tmp/fit/f.json" --clusters 4 --texture-resolution 8 --strands-scene "$tmp/fit/s.json" 2>"$tmp/fit.err" &&
   [ -s "$tmp/fit/f.fit0.fzt" ] && grep -q '"profile"' "$tmp/fit/f.json" && grep -q '"file" : "../e.hair"' "$tmp/fit/s.json" &&
   grep -q "→ 4 clusters" "$tmp/fit.err" &&
   "$vkhair" render "$tmp/fit/f.json" -o "$tmp/fit/f.png" --size 48x48 --antialias 1 --validate --stats >"$tmp/fit.out" 2>&1 &&
   grep -q " [1-9][0-9]* slices" "$tmp/fit.out"; then ok; else bad "fit: $(cat "$tmp/fit.err" "$tmp/fit.out" 2>/dev/null)"; fi
"$vkhair" fit "$tmp/e.hair" -o "$tmp/fit/g.json" --clusters 4 --texture-resolution 8 -q
if cmp -s "$tmp/fit/f.fit0.fzt" "$tmp/fit/g.fit0.fzt" && [ "$(sed 1d "$tmp/fit/f.json" | sed 's/"f\.fit/"g.fit/')" = "$(sed 1d "$tmp/fit/g.json")" ]; then ok; else bad "fit is not deterministic"; fi
# An error bound instead of a count: the summary says how many it took.
if "$vkhair" fit "$tmp/e.hair" -o "$tmp/fit/m.json" --max-error 0.01 --texture-resolution 8 2>"$tmp/fit.err" &&
   grep -q "max-error 0.01 took [0-9]* clusters" "$tmp/fit.err" && [ -s "$tmp/fit/m.fit0.fzt" ]; then ok; else bad "fit --max-error: $(cat "$tmp/fit.err")"; fi
expect_usage fit-both "excludes" fit "$tmp/e.hair" -o "$tmp/fit/n.json" --clusters 4 --max-error 0.01
expect_usage fit-bound "--max-error" fit "$tmp/e.hair" -o "$tmp/fit/n.json" --max-error -1
expect_usage fit-width "--strand-width: must be more than 0, got -1" fit "$tmp/e.hair" -o "$tmp/fit/n.json" --strand-width -1
"$vkhair" fit "$tmp/e.hair" >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "fit without -o exits 2"
expect_fail fit-missing "none.hair" fit "$tmp/none.hair" -o "$tmp/out/f.json"
head -c 300 "$tmp/e.hair" >"$tmp/trunc.hair"
expect_fail fit-trunc "trunc.hair: byte 300: truncated" fit "$tmp/trunc.hair" -o "$tmp/out/f.json"
expect_fail fit-nodir "does not exist" fit "$tmp/e.hair" -o "$tmp/nodir/f.json"
expect_fail fit-ext "must be a .json" fit "$tmp/e.hair" -o "$tmp/out/f.png"
expect_fail fit-data-width "give --strand-width" fit "$tmp/e.data" -o "$tmp/out/f.json"
# The same name as `vkhair render MODEL --strand-width`; --width still works.
mkdir -p "$tmp/fitw"
if "$vkhair" fit "$tmp/e.data" -o "$tmp/fitw/a.json" --strand-width 0.0002 --clusters 4 --texture-resolution 8 -q &&
   "$vkhair" fit "$tmp/e.data" -o "$tmp/fitw/b.json" --width 0.0002 --clusters 4 --texture-resolution 8 -q &&
   cmp -s "$tmp/fitw/a.fit0.fzt" "$tmp/fitw/b.fit0.fzt"; then ok; else bad "fit --strand-width / --width"; fi
printf 'HAIR' >"$tmp/one.hair"; head -c 124 /dev/zero >>"$tmp/one.hair"
expect_fail fit-empty "one.hair" fit "$tmp/one.hair" -o "$tmp/out/f.json"
expect_fail fit-clusters "--clusters" fit "$tmp/e.hair" -o "$tmp/out/f.json" --clusters 0
# A strand model rendered as it is, framed by its bounds (.data: a width
# from its extent); its frame is the fitted scene's, so the two images match
# in size; bad models refused with nothing written.
if "$vkhair" render "$tmp/e.hair" -o "$tmp/fit/m.png" --size 48x48 --antialias 1 --validate -q 2>"$tmp/model.err" &&
   "$vkhair" render "$tmp/e.data" -o "$tmp/fit/d.png" --size 48x48 --antialias 1 --validate -q 2>>"$tmp/model.err" &&
   [ -s "$tmp/fit/m.png" ] && [ -s "$tmp/fit/d.png" ]; then ok; else bad "render MODEL: $(cat "$tmp/model.err")"; fi
expect_fail render-model-trunc "trunc.hair: byte 300: truncated" render "$tmp/trunc.hair" -o "$tmp/out/m.png"
expect_fail render-model-empty "no points" render "$tmp/one.hair" -o "$tmp/out/m.png"
expect_fail render-strand-width "--strand-width is for strand models" render "$scenes/fig7_6.json" -o "$tmp/out/m.png" --strand-width 0.001

# Explicit strands: the exported .hair drawn as a scene node; a missing or
# wrong strand file is refused with its position.
printf '{"format": "vkhair-scene", "image": {"width": 32, "height": 32, "antialias": 1},\n "nodes": [{"name": "s", "strands": {"file": "e.hair"}}]}\n' >"$tmp/strands.json"
if "$vkhair" render "$tmp/strands.json" -o "$tmp/strands.png" --validate --stats >"$tmp/strands.out" 2>&1 &&
   grep -q " 0 slices (0 triangles), [1-9][0-9]* fragments" "$tmp/strands.out"; then ok; else bad "strands scene: $(cat "$tmp/strands.out")"; fi
printf '{"format": "vkhair-scene",\n "nodes": [{"name": "s",\n  "strands": {"file": "none.hair"}}]}\n' >"$tmp/strands-missing.json"
expect_fail strands-missing "strands-missing.json:3:" render "$tmp/strands-missing.json" -o "$tmp/out/x.png"
head -c 300 "$tmp/e.hair" >"$tmp/trunc.hair"
printf '{"format": "vkhair-scene",\n "nodes": [{"name": "s", "strands": {"file": "trunc.hair"}}]}\n' >"$tmp/strands-trunc.json"
expect_fail strands-trunc "trunc.hair: byte 300: truncated" render "$tmp/strands-trunc.json" -o "$tmp/out/x.png"
# A strands node whose file holds no strands draws nothing: refused, named.
python3 -c 'import struct,sys; open(sys.argv[1],"wb").write(b"HAIR"+struct.pack("<IIII5f",0,0,2,0,0,0,1,1,1)+bytes(88))' "$tmp/zero.hair"
printf '{"format": "vkhair-scene",\n "nodes": [{"name": "s", "strands": {"file": "zero.hair"}}]}\n' >"$tmp/strands-zero.json"
expect_fail strands-zero "zero.hair: the file holds no strands (node 's' would draw nothing)" render "$tmp/strands-zero.json" -o "$tmp/out/x.png"
# A node pool larger than one storage binding is lowered with a warning.
"$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/pool.png" --size 16x16 --node-pool-mib 2048 2>"$tmp/err"
if grep -q "warning: --node-pool-mib 2048 is more than" "$tmp/err" && [ -f "$tmp/pool.png" ]; then ok; else bad "node pool warning: $(cat "$tmp/err")"; fi
# Progress lines appear on a terminal (with the time left), never with -q or
# into a pipe. `script` gives the terminal; VKHAIR_PROGRESS_AFTER=0 shows the
# line for work under a second, so a small frame in many buckets will do.
progress_run() { VKHAIR_PROGRESS_AFTER=0 script -qec "$vkhair render --fzt $tmp/w.fzt -o $tmp/prog.png --size 256x256 --antialias 1 --node-pool-mib 0.0625 $*" /dev/null | tr '\r' '\n'; }
if command -v script >/dev/null; then
  progress_run >"$tmp/prog.tty"
  progress_run -q >"$tmp/prog.quiet"
  VKHAIR_PROGRESS_AFTER=0 "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/prog.png" --size 256x256 --antialias 1 --node-pool-mib 0.0625 2>"$tmp/prog.pipe"
  if grep -q "vkhair: rendering: 100.0%" "$tmp/prog.tty" && grep -q "s left" "$tmp/prog.tty" &&
     ! grep -q "rendering" "$tmp/prog.quiet" && ! grep -q "rendering" "$tmp/prog.pipe"; then ok
  else bad "progress: tty: $(tail -c 300 "$tmp/prog.tty"); quiet: $(cat "$tmp/prog.quiet"); pipe: $(cat "$tmp/prog.pipe")"; fi
fi
"$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/nodir/x.png" --size 16x16 --validate 2>"$tmp/err"
if grep -q "nodir/x.png" "$tmp/err" && ! grep -q "\.tmp-" "$tmp/err"; then ok; else bad "temp name in error: $(cat "$tmp/err")"; fi
# Memory running out is a message and exit 1, not an abort (issue #26): a
# 256³ texture at 1024² under a 1.4 GB address-space cap. Not under AddressSanitizer,
# whose shadow memory needs more address space than any cap leaves.
if ldd "$vkhair" | grep -q libasan; then
  echo "skip: host out-of-memory under ulimit -v (an AddressSanitizer build)"
else
  python3 - "$scenes/straight.json" "$tmp/bigtex.json" "$scenes" <<'PY2'
import json, os, sys
s = json.loads("".join(l for l in open(sys.argv[1]) if not l.lstrip().startswith("//")))
s["textures"]["straight"]["recipe"]["resolution"] = 256
s["nodes"][0]["mesh"]["file"] = os.path.join(sys.argv[3], s["nodes"][0]["mesh"]["file"])
json.dump(s, open(sys.argv[2], "w"))
PY2
  # Which runs out first, the host's allocations or lavapipe's (its device
  # memory is host memory too), depends on how much address space the loaded
  # libraries take: either is a message naming what to lower, exit 1.
  rm -rf "$tmp/out" && mkdir -p "$tmp/out"
  # It needs about 1.8 GB of address space (at 256² it fits since the atlas
  # is written in place on lavapipe).
  prlimit --as=1400000000 "$vkhair" render "$tmp/bigtex.json" -o "$tmp/out/x.png" --size 1024x1024 2>"$tmp/err"
  rc=$?
  if [ "$rc" -eq 1 ] && [ -z "$(ls -A "$tmp/out")" ] &&
     { grep -qF "vkhair render: out of host memory: the input asks for more than this machine can allocate; lower --size" "$tmp/err" ||
       grep -qF "vkhair: out of device memory: llvmpipe" "$tmp/err"; }; then ok
  else bad "host-oom: exit $rc, $(cat "$tmp/err")"; fi
fi

# Frames of a moving scene (issue #24): one file a frame, the same frame
# whichever range holds it (a render farm's pieces), a turntable of a still
# scene; bad ranges, patterns and folders refused before any frame.
turn=("$scenes/fig7_9_turn.json" --size 32x32 --antialias 1 --shadows off --validate -q)
if "$vkhair" render "${turn[@]}" --frames 0:2 -o "$tmp/anim/f_%03d.png" &&
   [ -s "$tmp/anim/f_000.png" ] && [ -s "$tmp/anim/f_002.png" ] && [ ! -e "$tmp/anim/f_003.png" ] &&
   ! cmp -s "$tmp/anim/f_000.png" "$tmp/anim/f_002.png"; then ok; else bad "--frames 0:2"; fi
if "$vkhair" render "${turn[@]}" --frames 2 -o "$tmp/piece/f_%03d.png" &&
   cmp -s "$tmp/anim/f_002.png" "$tmp/piece/f_002.png"; then ok; else bad "frame 2 alone differs from frame 2 of 0:2"; fi
if "$vkhair" render "$scenes/fig7_5.json" --size 32x32 --antialias 1 --validate -q --frames 0:1 --turntable \
     -o "$tmp/tt/t%d.png" && [ -s "$tmp/tt/t1.png" ] && ! cmp -s "$tmp/tt/t0.png" "$tmp/tt/t1.png"; then ok; else bad "--turntable"; fi
frames_usage() { # NAME NEEDLE ARGS...: exit 2, the message, and no frame written
  local name=$1 needle=$2
  shift 2
  rm -rf "$tmp/none"
  "$vkhair" render "$@" >/dev/null 2>"$tmp/uerr"
  local rc=$?
  if [ $rc -eq 2 ] && grep -qF -- "$needle" "$tmp/uerr" && [ -z "$(ls -A "$tmp/none" 2>/dev/null)" ]; then ok
  else bad "$name: exit $rc, $(cat "$tmp/uerr")"; fi
}
frames_usage pattern "frame number's place" "${turn[@]}" --frames 0:2 -o "$tmp/none/f.png"
if "$vkhair" render "${turn[@]}" --frames 2 -o "$tmp/one.png" && cmp -s "$tmp/anim/f_002.png" "$tmp/one.png"; then ok; else bad "--frames 2 -o one.png"; fi
frames_usage two-patterns "one %d or %0Nd" "${turn[@]}" --frames 0:2 -o "$tmp/none/f%d_%d.png"
frames_usage order "comes before the first" "${turn[@]}" --frames 3:1 -o "$tmp/none/f%d.png"
frames_usage range "expected A:B" "${turn[@]}" --frames 1-3 -o "$tmp/none/f%d.png"
frames_usage still "has no motion" "$scenes/fig7_5.json" --frames 0:1 -o "$tmp/none/f%d.png"
frames_usage turntable "give them with --frames" "$scenes/fig7_5.json" --turntable -o "$tmp/none/f.png"
frames_usage all-still "no motion to take its frames from" "$scenes/fig7_5.json" --turntable --frames all -o "$tmp/none/f%d.png"
: >"$tmp/blocker"
expect_fail folder "cannot make the output folder" render "${turn[@]}" --frames 0:1 -o "$tmp/blocker/f%d.png"

finish vkhair_cli
