#!/usr/bin/env bash
# Builds vkhair and runs the main job: renders the default scene — long wavy
# hair on the head (scenes/fig7_9.json, thesis Fig. 7.9) — with the Vulkan
# renderer (on lavapipe when there is no GPU) to out/head.png at 512×512.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${VKHAIR_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
export MESA_VK_IGNORE_CONFORMANCE_WARNING=1
mkdir -p out
"$build/engine/vkhair" render scenes/fig7_9.json -o out/head.png --size 512x512 --stats
echo "wrote out/head.png"
