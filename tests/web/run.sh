#!/usr/bin/env bash
# Runs one browser test of the web viewer (web/, docs/web.md) in headless Chromium:
#   tests/web/run.sh SCRIPT.mjs ARGS...       (tests/web/CMakeLists.txt passes the tools)
# Installs web/'s npm packages from the committed lock file (npm ci, once per lock file; the
# install is shared by the tests and serialized with flock).
# Exit codes: the test's, or 77 (skipped, with the reason on stdout) when node, npm, Chromium
# or the npm packages are not available.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
script=$1
shift

skip() {
  echo "skipped: $*"
  exit 77
}
command -v node >/dev/null 2>&1 || skip "node is missing (scripts/setup.sh installs nodejs)"
command -v npm >/dev/null 2>&1 || skip "npm is missing (scripts/setup.sh installs it)"
major=$(node -p 'process.versions.node.split(".")[0]')
[ "$major" -ge 18 ] || skip "node $(node --version) is too old (18 or later)"
chromium=${CURVIFY_CHROMIUM:-/usr/bin/chromium}
[ -x "$chromium" ] || skip "no Chromium at $chromium (Debian package chromium, which scripts/setup.sh installs; or set CURVIFY_CHROMIUM)"

mkdir -p "$repo/.cache"
lock=$(sha256sum "$repo/web/package-lock.json" | cut -d' ' -f1)
stamp="$repo/web/node_modules/.curvify-lock"
(
  flock 9
  if [ "$(cat "$stamp" 2>/dev/null)" != "$lock" ]; then
    echo "run.sh: npm ci in web/" >&2
    (cd "$repo/web" && npm ci --no-audit --no-fund --loglevel=error >&2) || exit 77
    echo "$lock" >"$stamp"
  fi
) 9>"$repo/.cache/web-npm.lock" || skip "npm ci in web/ failed (offline?)"

export CURVIFY_CHROMIUM=$chromium
exec node "$repo/tests/web/$script" "$@"
