#!/usr/bin/env bash
# Builds vkhair and runs the main job: bakes the default curly fuzzy texture
# and writes its preview image (out/curly.fzt, out/curly.png).
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${VKHAIR_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
mkdir -p out
"$build/texelgen/fzt-bake" --preset curly -o out/curly.fzt --preview out/curly.png
echo "wrote out/curly.fzt and out/curly.png"
