#!/usr/bin/env bash
# Runs the README's example commands (its sh blocks' lines that start with
# build/, and the mkdir of their scratch folder), in the order written, from a copy of the repository root's
# scenes/ and docs/, with this build's tools and the validation layer on
# for renders; `vkhair view` is left out (it
# needs a display: tests/cli/vkhair_view_test.sh covers it).
# Usage: readme_test.sh REPO VKHAIR FZT_BAKE
set -u
repo=$1 vkhair=$2 bake=$3
source "$(dirname "$0")/lib.sh"
work=$tmp/readme
mkdir -p "$work"
cp -r "$repo/scenes" "$repo/docs" "$work/"
cd "$work"
n=0
while IFS= read -r line; do
  cmd=${line%%#*}                      # drop the trailing comment
  case $cmd in *" view "*) continue ;; esac
  # The validation layer on, as in every GPU test (any message fails the run).
  case $cmd in build/engine/vkhair\ render*|build/engine/vkhair\ bench*) cmd="$cmd --validate" ;; esac
  cmd=${cmd//build\/engine\/vkhair/$vkhair}
  cmd=${cmd//build\/texelgen\/fzt-bake/$bake}
  n=$((n + 1))
  if bash -c "$cmd" >"$tmp/out.txt" 2>&1; then ok; else bad "README command failed: $line: $(tail -3 "$tmp/out.txt")"; fi
done < <(awk '/^```sh/{inblock=1; next} /^```/{inblock=0} inblock && (/^build\// || /^mkdir /)' "$repo/README.md")
[ "$n" -ge 10 ] && ok || bad "found only $n README commands"
finish readme_commands
