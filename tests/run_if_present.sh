#!/usr/bin/env bash
# run_if_present.sh PATH COMMAND...: runs COMMAND when PATH exists; otherwise exits 77
# (CTest: skipped). For a test that reads what its setup fixture writes: CTest runs the test
# even when that fixture was skipped, and a skipped setup must skip the test, not fail it.
set -euo pipefail
path=$1
shift
if [ ! -e "$path" ]; then
  echo "skipped: $path is missing (its setup fixture was skipped)"
  exit 77
fi
exec "$@"
