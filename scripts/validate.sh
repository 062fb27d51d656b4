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
# shellcheck source=npm-package.sh
source "$repo/scripts/npm-package.sh"
npm_package validate.sh gltf-validator "$version" "validation skipped"
CURVIFY_NPM_CACHE="$cache" exec node "$repo/scripts/validate.mjs" "$@"
