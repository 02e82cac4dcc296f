#!/usr/bin/env bash
# vkhair command line: a render works (PNG and EXR, validation clean), and a
# missing, malformed or corrupt .fzt or a bad flag fails with a clear message,
# a non-zero exit and no output file.
# Usage: vkhair_cli_test.sh VKHAIR FZT_BAKE
set -u
vkhair=$1
bake=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }

expect_fail() {
  local name=$1 needle=$2
  shift 2
  rm -rf "$tmp/out"; mkdir -p "$tmp/out"
  if "$vkhair" "$@" >"$tmp/stdout" 2>"$tmp/stderr"; then bad "$name: exit 0"; return; fi
  if ! grep -qF -- "$needle" "$tmp/stderr"; then bad "$name: stderr lacks '$needle': $(cat "$tmp/stderr")"; return; fi
  if [ -n "$(ls -A "$tmp/out")" ]; then bad "$name: left files: $(ls -A "$tmp/out")"; return; fi
  ok
}

"$bake" --preset wavy --resolution 24 -o "$tmp/w.fzt" -q
if "$vkhair" render --help | grep -q -- "--node-pool-mib"; then ok; else bad "render --help"; fi
if "$vkhair" bench --help | grep -q -- "--repeat"; then ok; else bad "bench --help"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/w.png" --size 64x48 --validate --json >"$tmp/j" &&
   grep -q '"buckets"' "$tmp/j" && [ -s "$tmp/w.png" ]; then ok; else bad "render png"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/w.exr" --size 32x32 --validate && [ -s "$tmp/w.exr" ]; then ok; else bad "render exr"; fi
if "$vkhair" render --fzt "$tmp/w.fzt" -o "$tmp/s.png" --size 32x32 --stats | grep -q "fragments"; then ok; else bad "--stats"; fi

expect_fail missing "no such file" render --fzt "$tmp/none.fzt" -o "$tmp/out/x.png"
printf 'this is not a fuzzy texture, only some text long enough for a header to be read ....' >"$tmp/junk.fzt"
expect_fail malformed "bad magic" render --fzt "$tmp/junk.fzt" -o "$tmp/out/x.png"
head -c 2000 "$tmp/w.fzt" >"$tmp/trunc.fzt"
expect_fail truncated "truncated" render --fzt "$tmp/trunc.fzt" -o "$tmp/out/x.png"
cp "$tmp/w.fzt" "$tmp/corrupt.fzt"
size=$(stat -c %s "$tmp/corrupt.fzt")
printf '\x55' | dd of="$tmp/corrupt.fzt" bs=1 seek=$((size - 100)) conv=notrunc status=none
expect_fail corrupt "checksum mismatch" render --fzt "$tmp/corrupt.fzt" -o "$tmp/out/x.png"
expect_fail size "--size" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --size 0x10
expect_fail ext "unsupported image type" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.bmp" --size 16x16
expect_fail light "--light" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --light spot:1,2,3
expect_fail eye "--eye" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --eye 1,2
expect_fail device "no Vulkan device matches" render --fzt "$tmp/w.fzt" -o "$tmp/out/x.png" --device nosuchgpu

echo "vkhair_cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
