#!/usr/bin/env bash
# Renders every scene in scenes/ from three sides — its own camera, then
# turned 120° and 240° about the vertical (a moving scene: frames 0, 20 and
# 77 from its camera) — into one small strip a scene,
# docs/images/gallery/NAME.jpg (3 × 192² JPEG, about 20 KB), which the
# README and scenes/README.md show. fig7_9_strands needs out/head.hair (the
# README's scratch folder); it is exported first when missing. Run on purpose after a
# change of the look, from any folder:
#   tools/gallery.sh              # every scene
#   tools/gallery.sh fig7_9 bob   # only these
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VKHAIR_BUILD_DIR:-build}
vkhair="$build/engine/vkhair"
[ -x "$vkhair" ] || { echo "gallery: $vkhair not built (cmake --build $build)" >&2; exit 1; }
command -v oiiotool >/dev/null || { echo "gallery: oiiotool not found (apt-get install openimageio-tools)" >&2; exit 1; }
export MESA_VK_IGNORE_CONFORMANCE_WARNING=1
out=docs/images/gallery
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
size=192
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for f in scenes/*.json; do names+=("$(basename "$f" .json)"); done
fi
for name in "${names[@]}"; do
  scene="scenes/$name.json"
  [ -f "$scene" ] || { echo "gallery: no scene $scene" >&2; exit 1; }
  if [ "$name" = fig7_9_strands ] && [ ! -f out/head.hair ]; then
    mkdir -p out
    "$vkhair" export scenes/fig7_9.json --hair out/head.hair -q
  fi
  # The scene's own orbit azimuth (every scene here has an orbit camera).
  azimuth=$(grep -o '"azimuth": *-\?[0-9.]*' "$scene" | head -1 | grep -o -- '-\?[0-9.]*$' || echo 0)
  views=()
  if grep -q '"motion"' "$scene"; then
    # A moving scene: three of its frames from its own camera (rest, turned,
    # nodding), not three sides.
    for f in 0 20 77; do
      "$vkhair" render "$scene" -q --size ${size}x$size --antialias 2 --frames $f \
        -o "$tmp/$name-$f.png"
      views+=("$tmp/$name-$f.png")
    done
  else
    for turn in 0 120 240; do
      a=$(awk -v a="$azimuth" -v t="$turn" 'BEGIN { print (a + t) % 360 }')
      "$vkhair" render "$scene" -q --size ${size}x$size --antialias 2 --azimuth "$a" \
        -o "$tmp/$name-$turn.png"
      views+=("$tmp/$name-$turn.png")
    done
  fi
  oiiotool "${views[@]}" --mosaic 3x1 --ch R,G,B -o "$tmp/$name.png"
  oiiotool "$tmp/$name.png" --attrib Compression jpeg:85 -o "$out/$name.jpg"
  echo "gallery: $out/$name.jpg"
done
