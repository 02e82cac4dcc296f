# Shared by the command-line tests: a scratch folder, pass/fail counting and
# expect_fail PROGRAM NAME NEEDLE ARGS... — the program must exit non-zero,
# print NEEDLE on stderr and leave nothing in $tmp/out.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }

expect_fail_with() {
  local program=$1 name=$2 needle=$3
  shift 3
  rm -rf "$tmp/out"
  mkdir -p "$tmp/out"
  if "$program" "$@" >"$tmp/stdout" 2>"$tmp/stderr"; then
    bad "$name: exit 0"
    return
  fi
  if ! grep -qF -- "$needle" "$tmp/stderr"; then
    bad "$name: stderr lacks '$needle': $(cat "$tmp/stderr")"
    return
  fi
  if [ -n "$(ls -A "$tmp/out")" ]; then
    bad "$name: left files: $(ls -A "$tmp/out")"
    return
  fi
  ok
}

finish() {
  echo "$1: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
