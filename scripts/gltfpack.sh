#!/usr/bin/env bash
# Runs gltfpack (npm package gltfpack, meshoptimizer's glTF packer), installed on first use
# into a local cache: $CURVIFY_CACHE (default <repo>/.cache/npm, gitignored), like
# scripts/validate.sh installs the validator. The tests make meshopt-compressed inputs with it;
# never post-process curvify's output with it (it drops CURVIFY_curved_space).
#
#   scripts/gltfpack.sh GLTFPACK_ARGS...
#
# Exit codes: gltfpack's own, or 77 when node/npm are missing or gltfpack could not be
# installed (tests skip).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cache=${CURVIFY_CACHE:-$repo/.cache/npm}
version=1.3.0

# shellcheck source=npm-package.sh
source "$repo/scripts/npm-package.sh"
npm_package gltfpack.sh gltfpack "$version" skipped
exec node "$cache/node_modules/gltfpack/cli.js" "$@"
