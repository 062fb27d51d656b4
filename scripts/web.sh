#!/usr/bin/env bash
# Opens a converted file in the web viewer (web/viewer.html, docs/web.md): serves the viewer and
# the file on 127.0.0.1 with Python's http.server and prints the URL to open in a browser.
#
#   scripts/web.sh FILE.glb|FILE.gltf [PORT]     (PORT: 0, the default, picks a free one)
#
# A .gltf's folder is served too (its .bin and images). The viewer's npm packages (three) are
# installed into web/node_modules from the committed lock file on first use (npm ci).
# Ctrl-C stops the server. Exit codes: 0 stopped, 1 usage or a missing file, 2 no python3 or
# npm, or the packages could not be installed.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/web.sh FILE.glb|FILE.gltf [PORT]" >&2
  exit 1
fi
file=$1
port=${2:-0}
if [ ! -f "$file" ]; then
  echo "web.sh: $file: no such file" >&2
  exit 1
fi
command -v python3 >/dev/null 2>&1 || { echo "web.sh: python3 is needed to serve the page" >&2; exit 2; }
if [ ! -f "$repo/web/node_modules/three/package.json" ]; then
  command -v npm >/dev/null 2>&1 || { echo "web.sh: npm is needed (scripts/setup.sh installs it)" >&2; exit 2; }
  echo "web.sh: installing the viewer's packages into web/node_modules (npm ci)" >&2
  (cd "$repo/web" && npm ci --no-audit --no-fund --loglevel=error >&2) ||
    { echo "web.sh: npm ci failed in web/ (offline?)" >&2; exit 2; }
fi

# One folder to serve: the viewer (links into web/) and the file's folder as files/.
root=$(mktemp -d "${TMPDIR:-/tmp}/curvify-web.XXXXXX")
server=
# The server runs as a child so that a TERM to this script stops it too (Ctrl-C reaches both).
trap '[ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$root"' EXIT
trap 'exit 0' INT TERM
for entry in viewer.html viewer.js src node_modules; do ln -s "$repo/web/$entry" "$root/$entry"; done
ln -s "$(cd "$(dirname "$file")" && pwd)" "$root/files"
name=$(basename "$file")

python3 -c "$(cat <<'PY'
import functools, http.server, sys, urllib.parse
root, port, name = sys.argv[1], int(sys.argv[2]), sys.argv[3]

class Quiet(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      '.js': 'text/javascript', '.glb': 'model/gltf-binary',
                      '.gltf': 'model/gltf+json', '.wasm': 'application/wasm'}
    def log_message(self, *args):
        pass

server = http.server.ThreadingHTTPServer(('127.0.0.1', port), functools.partial(Quiet, directory=root))
url = f'http://127.0.0.1:{server.server_address[1]}/viewer.html?src=files/{urllib.parse.quote(name)}'
print(url, flush=True)
print('web.sh: serving; Ctrl-C stops', file=sys.stderr, flush=True)
try:
    server.serve_forever()
except KeyboardInterrupt:
    pass
PY
)" "$root" "$port" "$name" &
server=$!
wait "$server"
