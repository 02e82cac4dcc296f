#!/usr/bin/env bash
# Runs tests/blender/vkhair_io_test.py in a headless Blender, or skips (exit
# 77, CTest's SKIP_RETURN_CODE) saying why when Blender is not installed.
# Usage: run_blender_test.sh MODEL.hair
set -u
if ! command -v blender >/dev/null; then
  echo "vkhair_io: skipped: Blender is not installed (apt-get install blender python3-numpy)"
  exit 77
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
blender -b --factory-startup --python "$(dirname "$0")/vkhair_io_test.py" -- "$1" "$scratch" 2>&1 |
  grep -E "FAIL|round trip|vkhair_io|Error"
exit "${PIPESTATUS[0]}"
