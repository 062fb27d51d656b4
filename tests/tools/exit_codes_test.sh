#!/usr/bin/env bash
# One exit-code scheme for every tool (docs/exit-codes.md): --help and --version exit 0, an
# unknown option and a missing argument exit 1 (usage), and each --help names the scheme.
#   exit_codes_test.sh TOOL...
set -uo pipefail
failed=0
expect() {  # CODE TOOL ARGS...
  local want=$1 tool=$2
  shift 2
  "$tool" "$@" >/dev/null 2>&1
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $(basename "$tool") $*: exit $got, expected $want"
    failed=1
  fi
}
for tool in "$@"; do
  expect 0 "$tool" --help
  expect 0 "$tool" --version
  expect 1 "$tool" --no-such-option x
  expect 1 "$tool"  # every tool needs an argument
  if ! "$tool" --help 2>&1 | grep -q 'docs/exit-codes.md'; then
    echo "FAIL: $(basename "$tool") --help does not name docs/exit-codes.md"
    failed=1
  fi
done
[ "$failed" -eq 0 ] && echo "exit codes: $# tools follow docs/exit-codes.md"
exit "$failed"
