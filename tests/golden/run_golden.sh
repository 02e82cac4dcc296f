#!/usr/bin/env bash
# Renders one golden case with the validation layer on and compares it with
# its reference. On failure the actual and diff images stay in OUT_DIR.
# Usage: run_golden.sh NAME FZT_BAKE VKHAIR VKHAIR_COMPARE OUT_DIR
set -euo pipefail
name=$1 bake=$2 vkhair=$3 compare=$4 out=$5
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cases.sh"
mkdir -p "$out"
for c in "${GOLDEN_CASES[@]}"; do
  IFS='|' read -r n bakeArgs renderArgs <<<"$c"
  [ "$n" = "$name" ] || continue
  if [[ $bakeArgs == @* ]]; then
    # shellcheck disable=SC2086
    "$vkhair" render "$here/../../${bakeArgs#@}" -o "$out/$name.png" $renderArgs --validate
  else
    # shellcheck disable=SC2086
    "$bake" $bakeArgs -o "$out/$name.fzt" -q
    # shellcheck disable=SC2086
    "$vkhair" render --fzt "$out/$name.fzt" -o "$out/$name.png" $GOLDEN_RENDER_COMMON $renderArgs --validate
  fi
  "$compare" "$out/$name.png" "$here/$name.png" --tolerance "$here/$name.tolerance.json" \
    --diff "$out/$name.diff.png"
  exit $?
done
echo "run_golden: no case named $name" >&2
exit 2
