#!/usr/bin/env bash
# Checks glTF files with the Khronos glTF-Validator (npm package gltf-validator), installed
# on first use into a local cache: $CURVIFY_CACHE (default <repo>/.cache/npm, gitignored).
#
#   scripts/validate.sh FILE_OR_FOLDER...   folders are searched for .gltf and .glb files
#
# Prints each file's error/warning/info counts and every error and warning.
# Exit codes: 0 no errors, 1 errors (or unreadable files), 2 usage,
#             77 node/npm missing or the validator could not be installed (tests skip).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cache=${CURVIFY_CACHE:-$repo/.cache/npm}
version=2.0.0-dev.3.10

if [ $# -eq 0 ]; then
  echo "usage: scripts/validate.sh FILE_OR_FOLDER..." >&2
  exit 2
fi
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "validate.sh: node and npm are needed (scripts/setup.sh installs them); validation skipped" >&2
  exit 77
fi
if [ ! -f "$cache/node_modules/gltf-validator/package.json" ]; then
  mkdir -p "$cache"
  echo "validate.sh: installing gltf-validator@$version into $cache" >&2
  # One install at a time in the cache (the benchmark installs there too).
  if ! flock "$cache/.lock" npm install --prefix "$cache" --no-audit --no-fund --loglevel=error \
         "gltf-validator@$version" >&2; then
    echo "validate.sh: could not install gltf-validator (offline?); validation skipped" >&2
    exit 77
  fi
fi
CURVIFY_NPM_CACHE="$cache" exec node "$repo/scripts/validate.mjs" "$@"
