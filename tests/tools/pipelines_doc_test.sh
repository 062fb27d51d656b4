#!/usr/bin/env bash
# The jq lines of docs/pipelines.md, taken from the page itself, on two real batch reports:
# the gate (`jq -e ...`) passes on a report where every file converted and fails on one with
# a failure, and the listing prints that failure's error.
#   pipelines_doc_test.sh CURVIFY REPO
set -uo pipefail
curvify=$1
doc=$2/docs/pipelines.md
command -v jq >/dev/null || { echo "SKIP: no jq (scripts/setup.sh installs it)"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/curvify-pipelines-doc.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

gate=$(grep -m1 "^jq -e " "$doc") || fail "no 'jq -e' line in $doc"
listing=$(grep -m1 "^jq -r " "$doc" | sed 's/[[:space:]]*#.*$//') || fail "no 'jq -r' line in $doc"

mkdir -p "$work/in"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$work/in/good.obj"
printf 'v 0 0 0\nf 1 2 7\n' >"$work/in/bad.obj"

cd "$work"
"$curvify" in/good.obj -o good/ --quiet --report report.json >/dev/null 2>&1
bash -c "$gate" >/dev/null || fail "'$gate' fails on a report where every file converted"
[ -z "$(bash -c "$listing")" ] || fail "'$listing' lists failures where there are none"

"$curvify" in -o all/ --quiet --report report.json >/dev/null 2>&1
bash -c "$gate" >/dev/null && fail "'$gate' passes on a report with a failed file"
errors=$(bash -c "$listing")
grep -q "bad.obj" <<<"$errors" || fail "'$listing' does not print the failure: $errors"
echo "docs/pipelines.md: the jq gate and listing work on real reports"
