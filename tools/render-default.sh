#!/usr/bin/env bash
# Builds vkhair and runs the main job: bakes the default curly fuzzy texture
# (out/curly.fzt, with its preview out/curly-preview.png) and renders it with
# the Vulkan renderer to out/curly.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${VKHAIR_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
export MESA_VK_IGNORE_CONFORMANCE_WARNING=1
mkdir -p out
"$build/texelgen/fzt-bake" --preset curly -o out/curly.fzt --preview out/curly-preview.png
"$build/engine/vkhair" render --fzt out/curly.fzt -o out/curly.png --size 512x512 \
  --background 0.18,0.18,0.2,1 --stats
echo "wrote out/curly.png (and out/curly.fzt, out/curly-preview.png)"
