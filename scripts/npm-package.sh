# Sourced by scripts/validate.sh and scripts/gltfpack.sh: installs an npm package on first use
# into the local cache $cache (default <repo>/.cache/npm, gitignored).
#   npm_package CALLER PACKAGE VERSION SKIPPED
# Exits 77 (tests skip), printing "CALLER: ...; SKIPPED", when node/npm are missing or the
# install fails (offline?).
npm_package() {
  local caller=$1 package=$2 version=$3 skipped=$4
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "$caller: node and npm are needed (scripts/setup.sh installs them); $skipped" >&2
    exit 77
  fi
  [ -f "$cache/node_modules/$package/package.json" ] && return 0
  mkdir -p "$cache"
  echo "$caller: installing $package@$version into $cache" >&2
  # One install at a time in the cache (the validator, gltfpack and the benchmark share it).
  if ! flock "$cache/.lock" npm install --prefix "$cache" --no-audit --no-fund --loglevel=error \
         "$package@$version" >&2; then
    echo "$caller: could not install $package (offline?); $skipped" >&2
    exit 77
  fi
}
