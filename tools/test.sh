#!/usr/bin/env bash
# Builds vkhair and runs every test (the README's test command).
# Installs missing Debian packages first when run as root.
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${VKHAIR_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVKHAIR_WERROR="${VKHAIR_WERROR:-OFF}"
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure --timeout 600
