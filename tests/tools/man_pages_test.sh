#!/usr/bin/env bash
# The man pages (cmake/man.cmake) against the tools: each page exists and names every long
# option that the tool's --help lists.
#   man_pages_test.sh MAN_DIR TOOL...
set -euo pipefail
man_dir=$1
shift
for tool in "$@"; do
  name=$(basename "$tool")
  page="$man_dir/$name.1"
  [ -s "$page" ] || { echo "FAIL: no man page $page" >&2; exit 1; }
  for option in $("$tool" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
    escaped=$(printf '%s' "$option" | sed 's/-/\\-/g')  # help2man writes - as \-
    grep -qF -- "$escaped" "$page" || { echo "FAIL: $page does not mention $option" >&2; exit 1; }
  done
  echo "$page: every option of $name --help"
done
