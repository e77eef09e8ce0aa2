#!/usr/bin/env bash
# Installs whatever is missing, builds the page and serves it on localhost (PORT, default 8080).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
unset RUSTFLAGS
PORT="${PORT:-8080}"
echo
echo "stokesbed: building the page, then serving it at  http://127.0.0.1:${PORT}/  (Ctrl-C stops)"
exec trunk serve --release --port "$PORT"
