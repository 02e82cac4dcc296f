#!/usr/bin/env bash
# Builds vkhair and runs every test (the README's test command), then builds
# it again with AddressSanitizer and UndefinedBehaviorSanitizer and runs the
# unit and CLI tests there (not the golden images, the viewer or the README's
# commands, which test pixels and set-up, not memory).
# Checks formatting first (clang-format-14 over every tracked C++ file).
# Installs missing Debian packages first when run as root.
#   VKHAIR_SANITIZE=0 tools/test.sh     skips the sanitizer stage
set -euo pipefail
cd "$(dirname "$0")/.."
./tools/install-deps.sh
build=${VKHAIR_BUILD_DIR:-build}
# Formatting first: every tracked C++ file and shared GLSL header as
# .clang-format says (clang-format-14, Debian's), so that no commit fixes
# another's formatting after the fact.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  fmt=$(command -v clang-format-14 || command -v clang-format)
  git ls-files -z '*.cpp' '*.h' | xargs -0 "$fmt" --dry-run -Werror
  echo "tools/test.sh: formatting checked ($(git ls-files '*.cpp' '*.h' | wc -l) files)"
else
  echo "tools/test.sh: not a git checkout: formatting not checked"
fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVKHAIR_WERROR="${VKHAIR_WERROR:-OFF}"
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure --timeout 600

if [ "${VKHAIR_SANITIZE:-1}" != 0 ]; then
  asan=${VKHAIR_ASAN_BUILD_DIR:-build-asan}
  echo "tools/test.sh: the same tests under AddressSanitizer and UBSan ($asan)"
  # -O0: the quickest to build on CI's two cores (the tests' time is mostly
  # lavapipe's, which is not instrumented). Warnings are the first build's
  # business: GCC warns falsely under the sanitizers (maybe-uninitialized).
  cmake -S . -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE=-O0 \
    -DVKHAIR_SANITIZE=ON -DVKHAIR_BUILD_BENCHMARKS=OFF -DVKHAIR_WERROR=OFF
  cmake --build "$asan" -j "$(nproc)"
  ctest --test-dir "$asan" -j "$(nproc)" --output-on-failure --timeout 900 \
    -E "^golden_|^vkhair_view$|^readme_commands$"
fi
