#!/usr/bin/env bash
# Runs one libFuzzer harness for a while, from a seed corpus of the repo's own
# files. Findings (crash-*, leak-*, timeout-*) land in build-fuzz/findings/NAME/.
#   tools/fuzz.sh NAME SECONDS        NAME: scene | export | recipe | gltf | fzt | strands | image
# Builds build-fuzz/ with clang (-DVKHAIR_FUZZ=ON) first if needed.
set -euo pipefail
name=${1:?usage: tools/fuzz.sh scene|export|recipe|gltf|fzt|strands|image SECONDS} secs=${2:-600}
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${VKHAIR_FUZZ_BUILD:-$root/build-fuzz}")
case $name in scene|export|recipe|gltf|fzt|strands|image) ;; *) echo "tools/fuzz.sh: no harness '$name'" >&2; exit 2;; esac
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DVKHAIR_FUZZ=ON -DVKHAIR_BUILD_TESTS=OFF \
    -DVKHAIR_BUILD_BENCHMARKS=OFF >/dev/null
fi
ninja -C "$build" "fuzz_$name" >/dev/null

corpus=$build/corpus/$name findings=$build/findings/$name
extra=()
mkdir -p "$corpus" "$findings"
case $name in
  scene|export)
    if [ "$name" = scene ]; then cp "$root"/scenes/*.json "$corpus/"; else
      # What fuzz_export affords: each scene's explicit clusters, without
      # meshes, with its recipes at 12³ and roots at least 0.03 apart.
      python3 - "$root" "$corpus" <<'PY'
import glob, json, os, sys
for path in glob.glob(os.path.join(sys.argv[1], "scenes", "*.json")):
    s = json.loads("".join(l for l in open(path) if not l.lstrip().startswith("//")))
    s["nodes"] = [n for n in s.get("nodes", []) if "clusters" in n and not set(n) & {"mesh", "grow", "drape", "strands", "children"}]
    if not s["nodes"] or any("recipe" not in t for t in s.get("textures", {}).values()):
        continue
    for t in s["textures"].values():
        r = t["recipe"]
        r["resolution"] = 12
        roots = r.setdefault("roots", {})
        roots["poissonDistance"] = max(0.03, roots.get("poissonDistance", 0))
    json.dump(s, open(os.path.join(sys.argv[2], os.path.basename(path)), "w"), indent=1)
PY
    fi
    # A dictionary of the format's keys and words (from the scenes, so it
    # follows the format), for the byte mutator's share of the mutations.
    python3 - "$root" "$build/scene.dict" <<'PY'
import glob, json, os, sys
words = set()
def walk(v):
    if isinstance(v, dict):
        for k, x in v.items():
            words.add(k)
            walk(x)
    elif isinstance(v, list):
        for x in v:
            walk(x)
    elif isinstance(v, str) and len(v) < 40:
        words.add(v)
for path in glob.glob(os.path.join(sys.argv[1], "scenes", "*.json")):
    walk(json.loads("".join(l for l in open(path) if not l.lstrip().startswith("//"))))
with open(sys.argv[2], "w") as out:
    for i, w in enumerate(sorted(words)):
        w = w.replace("\\", "").replace('"', "")
        out.write('w%d="\\"%s\\""\n' % (i, w))
PY
    extra=(-dict="$build/scene.dict") ;;
  recipe) # the first byte picks the parser: even = recipe, odd = strand file
    python3 - "$root" "$corpus" <<'PY'
import json, glob, os, sys
root, out = sys.argv[1], sys.argv[2]
for path in glob.glob(os.path.join(root, "scenes", "*.json")):
    try:
        scene = json.load(open(path))
    except ValueError:  # scenes may hold comments, which recipes allow too
        continue
    for name, t in scene.get("textures", {}).items():
        if "recipe" in t:
            open(os.path.join(out, "r-%s-%s.json" % (os.path.basename(path), name)), "w").write(
                "R" + json.dumps(t["recipe"], indent=1))
PY
    for f in "$root"/tests/data/*.json; do
      [ -f "$f" ] || continue
      { printf 'R'; cat "$f"; } >"$corpus/r-$(basename "$f")"
      { printf 'S'; cat "$f"; } >"$corpus/s-$(basename "$f")"
    done ;;
  gltf) python3 "$root/tools/fuzz_seed_glb.py" "$corpus/tetrahedron.glb" ;;
  strands) # small .hair files with every optional array, and a .data (first byte picks)
    python3 - "$corpus" <<'PY'
import struct, sys
out = sys.argv[1]
strands = [[(0.1 * s, -0.05 * k, 0.02 * k) for k in range(4 + s)] for s in range(3)]
pts = [q for p in strands for q in p]
for flags in (2, 3, 7, 15, 31, 18):
    head = b"HAIR" + struct.pack("<IIII", len(strands), len(pts), flags, 3) + struct.pack("<5f", 0.1, 0.2, 0.5, 0.4, 0.3)
    head += b"fuzz seed".ljust(88, b"\0")
    body = b""
    if flags & 1:
        body += b"".join(struct.pack("<H", len(p) - 1) for p in strands)
    else:  # the default segment count for every strand
        head = head[:8] + struct.pack("<I", 4 * len(strands)) + head[12:]
        pts4 = [q for p in strands for q in p[:4]]
    use = pts if flags & 1 else pts4
    body += b"".join(struct.pack("<3f", *q) for q in use)
    for bit in (4, 8):
        if flags & bit:
            body += b"".join(struct.pack("<f", 0.5) for _ in use)
    if flags & 16:
        body += b"".join(struct.pack("<3f", 0.3, 0.2, 0.1) for _ in use)
    open("%s/h-%d.hair" % (out, flags), "wb").write(b"\0" + head + body)
data = struct.pack("<i", len(strands)) + b"".join(struct.pack("<i", len(p)) + b"".join(struct.pack("<3f", *q) for q in p) for p in strands)
open("%s/d.data" % out, "wb").write(b"\1" + data)
PY
    ;;
  image) # the goldens (PNG) and a small EXR; the first byte picks the reader (even: PNG)
    for f in "$root"/tests/golden/fig7_1_straight.png "$root"/tests/golden/scene_strands.png; do
      { printf '\0'; cat "$f"; } >"$corpus/p-$(basename "$f")"
    done
    # An 8² EXR rendered by the normal build, if there is one.
    bake=${VKHAIR_BAKE:-$root/build/texelgen/fzt-bake} vkhair=${VKHAIR_BIN:-$root/build/engine/vkhair}
    if [ -x "$bake" ] && [ -x "$vkhair" ]; then
      scratch=$(mktemp -d)
      if "$bake" --preset straight --clusters 0 --resolution 8 -o "$scratch/t.fzt" -q &&
         "$vkhair" render --fzt "$scratch/t.fzt" --size 8x8 --antialias 1 -o "$scratch/t.exr" -q 2>/dev/null; then
        { printf '\1'; cat "$scratch/t.exr"; } >"$corpus/e-tiny.exr"
      fi
      rm -rf "$scratch"
    fi ;;
  fzt) # small bakes from the normal build, if there is one
    bake=${VKHAIR_BAKE:-$root/build/texelgen/fzt-bake}
    if [ -x "$bake" ]; then
      "$bake" --preset curly --resolution 12 -o "$corpus/curly12.fzt" -q
      "$bake" --preset straight --clusters 0 --resolution 8 -o "$corpus/straight8.fzt" -q
    fi ;;
esac
# -rss_limit_mb: an input of a few KB must not need more; -max_len keeps runs fast.
# From scenes/, so a scene's relative mesh paths resolve and its grow and
# drape rules are parsed rather than refused for a missing file.
cd "$root/scenes"
"$build/fuzz/fuzz_$name" "$corpus" "${extra[@]}" -max_total_time="$secs" -max_len=65536 \
  -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix="$findings/" 2>&1 |
  tee "$build/fuzz-$name.log" | grep -E "^#[0-9]+ +(DONE|INITED)|stat::|ERROR|SUMMARY|Test unit written" || true
echo "tools/fuzz.sh: $name: findings in $findings: $(ls "$findings" | wc -l)"
