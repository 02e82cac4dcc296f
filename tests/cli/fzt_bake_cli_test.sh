#!/usr/bin/env bash
# End-to-end checks of the fzt-bake command line: outputs, determinism, and
# that bad input fails cleanly (message, non-zero exit, no output file).
# Usage: fzt_bake_cli_test.sh FZT_BAKE DATA_DIR
set -u
bake=$1
data=$2
source "$(dirname "$0")/lib.sh"
expect_fail() { expect_fail_with "$bake" "$@"; }

# Help on every mode.
if "$bake" --help | grep -q -- "--poisson-distance"; then ok; else bad "--help"; fi
# Every option that takes a value states its default the same way.
missing=$("$bake" --help | python3 -c '
import re, sys
text = sys.stdin.read()
# Options with a value: "--name TYPE" then the description up to the next option.
for m in re.finditer(r"^  (-\w,)?(--[\w-]+) (\S[^\n]*\n)((?:\s{10,}[^\n]*\n)*)", text, re.M):
    name, rest = m.group(2), m.group(3) + m.group(4)
    if name in ("--output", "--info", "--strands", "--strands-from", "--dump-strands", "--preview", "--vdb"):
        continue  # files: no default
    if m.group(3).startswith("Needs:"):
        continue  # a flag
    if "default" not in rest:
        print(name)
')
if [ -z "$missing" ]; then ok; else bad "fzt-bake --help: no default for $missing"; fi
if "$bake" --version | grep -q '^fzt-bake [0-9]'; then ok; else bad "--version"; fi
# Help names what each value is (FILE, N|NXxNYxNZ, X,Y,Z), never CLI11's TEXT.
if "$bake" --help >"$tmp/help" && ! grep -q TEXT "$tmp/help" && grep -q -- "-o,--output FILE " "$tmp/help" &&
   grep -q -- "--lock-near X,Y,Z " "$tmp/help" && grep -q -- "--tension FLOAT in \[-1, 1\]" "$tmp/help"; then ok
else bad "fzt-bake --help placeholders: $(grep -E 'TEXT|output|lock-near|tension' "$tmp/help")"; fi
"$bake" --no-such-flag >/dev/null 2>&1; [ $? -eq 2 ] && ok || bad "usage error exits 2"
"$bake" >/dev/null 2>"$tmp/uerr"; [ $? -eq 2 ] && grep -q "nothing to do" "$tmp/uerr" && ok || bad "bare fzt-bake exits 2: $(cat "$tmp/uerr")"

# A bake with preview and strands, then --info both ways.
if "$bake" "$data/good_small.json" -o "$tmp/a.fzt" --preview "$tmp/a.png" \
    --dump-strands "$tmp/a.json" -q && [ -s "$tmp/a.fzt" ] && [ -s "$tmp/a.png" ] && [ -s "$tmp/a.json" ]; then
  ok
else
  bad "good bake"
fi
if "$bake" --info "$tmp/a.fzt" | grep -q "24 x 24 x 32"; then ok; else bad "--info"; fi
if "$bake" --info "$tmp/a.fzt" --json | grep -q '"nonEmptyCells"'; then ok; else bad "--info --json"; fi
if file "$tmp/a.png" 2>/dev/null | grep -q PNG || head -c 4 "$tmp/a.png" | grep -q PNG; then ok; else bad "preview is not PNG"; fi

# Determinism across thread counts, and --strands reproduces the grown bake.
"$bake" "$data/good_small.json" -o "$tmp/t1.fzt" --threads 1 -q
"$bake" "$data/good_small.json" -o "$tmp/t2.fzt" --threads 2 -q
if cmp -s "$tmp/t1.fzt" "$tmp/t2.fzt" && cmp -s "$tmp/t1.fzt" "$tmp/a.fzt"; then ok; else bad "thread determinism"; fi
"$bake" --strands "$tmp/a.json" --resolution 24x24x32 -o "$tmp/s.fzt" -q
if "$bake" --info "$tmp/s.fzt" --json | grep -q '"strandsFile"'; then ok; else bad "--strands bake"; fi
# Same density as the grown bake (provenance differs, so compare statistics).
a_total=$("$bake" --info "$tmp/a.fzt" --json | grep totalDensity)
s_total=$("$bake" --info "$tmp/s.fzt" --json | grep totalDensity)
if [ "$a_total" = "$s_total" ]; then ok; else bad "--strands density $a_total vs $s_total"; fi

# --strands-from: a synthetic helix lock written as .hair (by hand, from the
# published layout) and as .data is fitted into the cube and baked; the same
# fitted strands given directly (--dump-strands, then --strands) bake the same
# density, and both files give the same lock.
python3 - "$tmp/lock.hair" "$tmp/lock.data" <<'PY'
import math, struct, sys
strands = []
for s in range(40):
    a0 = 2 * math.pi * s / 40
    strands.append([(0.3 + 0.02 * math.cos(a0 + 6 * t / 30), 1.5 - 0.2 * t / 30,
                     0.1 + 0.02 * math.sin(a0 + 6 * t / 30)) for t in range(31)])
pts = sum(len(p) for p in strands)
head = b"HAIR" + struct.pack("<IIII", len(strands), pts, 1 | 2, 0) + struct.pack("<5f", 1, 0, 1, 1, 1)
head += b"synthetic helix lock".ljust(88, b"\0")
body = b"".join(struct.pack("<H", len(p) - 1) for p in strands)
body += b"".join(struct.pack("<3f", *q) for p in strands for q in p)
open(sys.argv[1], "wb").write(head + body)
data = struct.pack("<i", len(strands)) + b"".join(
    struct.pack("<i", len(p)) + b"".join(struct.pack("<3f", *q) for q in p) for p in strands)
open(sys.argv[2], "wb").write(data)
PY
"$bake" --strands-from "$tmp/lock.hair" --resolution 16x16x24 -o "$tmp/lock.fzt" --dump-strands "$tmp/lock.json" 2>"$tmp/lock.err"
"$bake" --strands-from "$tmp/lock.data" --resolution 16x16x24 -o "$tmp/lockd.fzt" -q
"$bake" --strands "$tmp/lock.json" --resolution 16x16x24 -o "$tmp/lockj.fzt" -q
l_total=$("$bake" --info "$tmp/lock.fzt" --json | grep -E "totalDensity|nonEmpty")
d_total=$("$bake" --info "$tmp/lockd.fzt" --json | grep -E "totalDensity|nonEmpty")
j_total=$("$bake" --info "$tmp/lockj.fzt" --json | grep -E "totalDensity|nonEmpty")
if [ -n "$l_total" ] && [ "$l_total" = "$j_total" ] && [ "$l_total" = "$d_total" ] &&
   grep -q "40 strands of .*lock.hair in the lock" "$tmp/lock.err"; then ok
else bad "--strands-from: $l_total / $d_total / $j_total; $(cat "$tmp/lock.err")"; fi
expect_fail lock-none "no strand of two points or more" --strands-from "$tmp/lock.hair" --lock-near 9,9,9 --lock-radius 0.1 -o "$tmp/out/x.fzt"
head -c 200 "$tmp/lock.hair" >"$tmp/lock-trunc.hair"
expect_fail lock-trunc "lock-trunc.hair: byte 200: truncated" --strands-from "$tmp/lock-trunc.hair" -o "$tmp/out/x.fzt"
expect_fail lock-range "--lock-strands: expected FIRST:COUNT" --strands-from "$tmp/lock.hair" --lock-strands 5 -o "$tmp/out/x.fzt"
# A range outside the model's 40 strands, or a negative count, is refused
# (not clamped to some other lock); --lock-radius alone is bad usage.
expect_fail lock-beyond "--lock-strands 30:20: " --strands-from "$tmp/lock.hair" --lock-strands 30:20 -o "$tmp/out/x.fzt"
expect_fail seed "--seed: must be 0 or more, got -3" --preset wavy --seed -3 -o "$tmp/out/x.fzt"
expect_fail lock-radius "--lock-radius: must be more than 0, got 0" --strands-from "$tmp/lock.hair" --lock-near 0,0,0 --lock-radius 0 -o "$tmp/out/x.fzt"
expect_fail lock-first "has 40 strands (0 … 39)" --strands-from "$tmp/lock.hair" --lock-strands 40:1 -o "$tmp/out/x.fzt"
expect_fail lock-negative "two whole numbers" --strands-from "$tmp/lock.hair" --lock-strands 0:-1 -o "$tmp/out/x.fzt"
expect_fail lock-radius-alone "--lock-radius goes with --lock-near" --strands-from "$tmp/lock.hair" --lock-radius 0.1 -o "$tmp/out/x.fzt"
"$bake" --strands-from "$tmp/lock.hair" --lock-radius 0.1 -o "$tmp/out/x.fzt" 2>/dev/null
if [ $? -eq 2 ]; then ok; else bad "--lock-radius alone: exit not 2"; fi
"$bake" --strands-from "$tmp/lock.hair" --lock-strands 0:40 --resolution 16x16x24 -o "$tmp/lockall.fzt" -q
if [ "$("$bake" --info "$tmp/lockall.fzt" --json | grep -E "totalDensity|nonEmpty")" = "$l_total" ]; then ok
else bad "--lock-strands 0:40 is not the whole model's lock"; fi

# Overwriting an existing output is atomic: a failed bake keeps the old file.
cp "$tmp/a.fzt" "$tmp/keep.fzt"
"$bake" "$data/bad_tension.json" -o "$tmp/keep.fzt" -q 2>/dev/null
if cmp -s "$tmp/a.fzt" "$tmp/keep.fzt"; then ok; else bad "failed bake touched existing output"; fi

# Bad input.
expect_fail syntax "bad_syntax.json:4:" "$data/bad_syntax.json" -o "$tmp/out/x.fzt"
expect_fail tension "field 'seeds[0].tension'" "$data/bad_tension.json" -o "$tmp/out/x.fzt"
expect_fail one-point "at least two control points" --strands "$data/one_point_strand.json" -o "$tmp/out/x.fzt"
expect_fail res0 "--resolution" --preset curly --resolution 0 -o "$tmp/out/x.fzt"
expect_fail res513 "--resolution" --preset curly --resolution 64x64x513 -o "$tmp/out/x.fzt"
expect_fail dist0 "--poisson-distance" --preset curly --poisson-distance 0 -o "$tmp/out/x.fzt"
expect_fail distneg "--poisson-distance" --preset curly --poisson-distance -1 -o "$tmp/out/x.fzt"
expect_fail tension-flag "--tension" --preset curly --tension 1.5 -o "$tmp/out/x.fzt"
expect_fail missing-recipe "missing.json" "$tmp/missing.json" -o "$tmp/out/x.fzt"
expect_fail nothing "nothing to do" --preset curly
printf 'not a fzt file at all, just text padding to be long enough for a header....' >"$tmp/junk.fzt"
expect_fail info-junk "bad magic" --info "$tmp/junk.fzt"
head -c 1000 "$tmp/a.fzt" >"$tmp/trunc.fzt"
expect_fail info-trunc "truncated" --info "$tmp/trunc.fzt"
expect_fail info-missing "no such file" --info "$tmp/nope.fzt"
# Nothing wrapped or silently ignored: a negative seed, --json without --info.
expect_fail seed-negative "--seed" --preset curly --seed -1 --resolution 8 -o "$tmp/out/x.fzt"
expect_fail json-no-info "--json requires --info" --preset curly --json --resolution 8 -o "$tmp/out/x.fzt"
if "$bake" --preset curly --seed -1 -o "$tmp/out/x.fzt" 2>/dev/null; then bad "seed -1: exit 0"; elif [ $? -eq 2 ]; then ok; else bad "seed -1: not the usage exit status 2"; fi
# Errors name the file asked for, never the temporary one written first.
"$bake" --preset curly --resolution 8 -o "$tmp/out/x.fzt" --preview "$tmp/nodir/p.png" -q 2>"$tmp/err"
if grep -q "nodir/p.png" "$tmp/err" && ! grep -q "\.tmp-" "$tmp/err" && [ ! -e "$tmp/out/x.fzt" ]; then ok; else bad "temp name or partial output: $(cat "$tmp/err")"; fi

# Host memory running out is a message and exit 1, not an abort (issue #26).
if ldd "$bake" | grep -q libasan; then
  echo "skip: host out-of-memory under ulimit -v (an AddressSanitizer build)"
else
  expect_fail_with prlimit host-oom "fzt-bake: out of host memory: the input asks for more than this machine can allocate; lower --resolution" --as=800000000 "$bake" --preset curly --resolution 512 -o "$tmp/out/big.fzt" -q
fi

finish fzt_bake_cli
