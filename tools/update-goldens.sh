#!/usr/bin/env bash
# Rewrites the golden reference images in tests/golden/ from the current build:
# every case, or only the cases named (tools/update-goldens.sh scene_fur ...).
# Run on purpose, after checking that a change of the images is intended;
# tests never write references.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VKHAIR_BUILD_DIR:-build}
cmake --build "$build"
source tests/golden/cases.sh
export VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json MESA_VK_IGNORE_CONFORMANCE_WARNING=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
only=" $* "
for c in "${GOLDEN_CASES[@]}"; do
  IFS='|' read -r name bakeArgs renderArgs <<<"$c"
  if [ $# -gt 0 ] && [[ $only != *" $name "* ]]; then continue; fi
  if [[ $bakeArgs == @* ]]; then
    # shellcheck disable=SC2086
    "$build/engine/vkhair" render "${bakeArgs#@}" -o "tests/golden/$name.png" $renderArgs --validate
  else
    # shellcheck disable=SC2086
    "$build/texelgen/fzt-bake" $bakeArgs -o "$tmp/$name.fzt" -q
    # shellcheck disable=SC2086
    "$build/engine/vkhair" render --fzt "$tmp/$name.fzt" -o "tests/golden/$name.png" \
      $GOLDEN_RENDER_COMMON $renderArgs --validate
  fi
  echo "updated tests/golden/$name.png"
done
