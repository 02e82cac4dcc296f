#!/usr/bin/env bash
# End-to-end checks of vkhair-compare: a golden comparison's verdict and
# exit status (0 within tolerance, 1 outside with a diff image, 2 on bad
# input), the likeness figures against an independent count, and that bad
# input fails cleanly (message naming the file, exit 2, no output).
# Usage: vkhair_compare_test.sh VKHAIR_COMPARE GOLDEN_DIR
set -u
compare=$1
golden=$2
source "$(dirname "$0")/lib.sh"
expect_fail() { expect_fail_with "$compare" "$@"; }
a=$golden/scene_fig7_9.png
b=$golden/scene_fig7_10.png

if "$compare" --help | grep -q -- "--over-hair FILE"; then ok; else bad "--help"; fi
if "$compare" --version | grep -q '^vkhair-compare [0-9]'; then ok; else bad "--version"; fi
"$compare" >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "bare vkhair-compare exits 2"
"$compare" "$a" "$a" >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "no --tolerance exits 2"

# A golden against itself: within any tolerance, rmse 0.
printf '{"maxRmse": 0, "maxError": 0, "maxFailFraction": 0, "failThreshold": 0}' >"$tmp/zero.json"
if "$compare" "$a" "$a" --tolerance "$tmp/zero.json" | grep -q "rmse 0.00000 .*: ok"; then ok
else bad "an image against itself"; fi
# Two different scenes: outside a zero tolerance, exit 1, the diff written.
"$compare" "$a" "$b" --tolerance "$tmp/zero.json" --diff "$tmp/diff.png" >"$tmp/stdout" 2>&1
[ $? -eq 1 ] && grep -q "OUTSIDE TOLERANCE" "$tmp/stdout" && [ -s "$tmp/diff.png" ] && ok ||
  bad "outside tolerance: $(cat "$tmp/stdout")"
# Likeness of an image with itself: IoU 1, RMS 0, every covered pixel counted.
if "$compare" "$a" "$a" --likeness --over-hair "$b" | tr '\n' ' ' |
   grep -q "^iou 1.0000 rms 0.0000 (covered 65536 and 65536 pixels, 65536 either) over hair: rms 0.0000"; then ok
else bad "likeness with itself: $("$compare" "$a" "$a" --likeness --over-hair "$b")"; fi

# Bad input: a missing file, a file that is not an image, images of two
# sizes, a tolerance file that does not parse or names an unknown field.
expect_fail "missing reference" "no-such.png" "$a" "$tmp/no-such.png" --likeness
printf 'not a png' >"$tmp/garbage.png"
expect_fail "not an image" "garbage.png" "$a" "$tmp/garbage.png" --likeness
"$compare" "$a" "$tmp/garbage.png" --likeness >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "not an image exits 2"
python3 - "$tmp/small.png" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
rows = b"".join(b"\0" + b"\x80\x40\x20\xff" * 2 for _ in range(2))  # 2x2 RGBA
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 6, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
open(sys.argv[1], "wb").write(png)
PY
expect_fail "two sizes" "differ in size" "$a" "$tmp/small.png" --likeness
printf '{"maxRmse": 0.1, "maxErr": 0.2}' >"$tmp/typo.json"
expect_fail "unknown tolerance field" "typo.json" "$a" "$a" --tolerance "$tmp/typo.json"
printf '{"maxRmse": 0.1,' >"$tmp/cut.json"
expect_fail "truncated tolerance" "cut.json" "$a" "$a" --tolerance "$tmp/cut.json" --diff "$tmp/out/d.png"

finish vkhair_compare
