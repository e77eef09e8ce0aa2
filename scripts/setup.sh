#!/usr/bin/env bash
# Install everything stokesbed needs that is missing. Idempotent, offline-safe (registries only).
set -euo pipefail
cd "$(dirname "$0")/.."
WB_VERSION=0.2.130
TRUNK_VERSION=0.21.14
export PATH="$HOME/.cargo/bin:$PATH"

step() { printf '\n== %s\n' "$*"; }

if ! rustup target list --installed | grep -q '^wasm32-unknown-unknown$'; then
  step "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi
rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy
rustup component list --installed 2>/dev/null | grep -q '^rustfmt' || rustup component add rustfmt

if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$WB_VERSION" ] \
   || ! command -v wasm-bindgen-test-runner >/dev/null; then
  step "cargo install wasm-bindgen-cli $WB_VERSION"
  cargo install wasm-bindgen-cli --version "$WB_VERSION" --locked \
    || cargo install wasm-bindgen-cli --version "$WB_VERSION" --force
fi

if [ "$(trunk --version 2>/dev/null | awk '{print $2}')" != "$TRUNK_VERSION" ]; then
  step "cargo install trunk $TRUNK_VERSION"
  CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    cargo install trunk --version "$TRUNK_VERSION" --locked
fi

if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  step "apt-get install chromium chromium-driver"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver
fi

if ! command -v parallel >/dev/null; then
  step "apt-get install parallel (GNU parallel, for stokesbed sweep)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends parallel
fi

if [ ! -x node_modules/.bin/wasm-opt ] && [ -f package.json ]; then
  step "npm ci (binaryen wasm-opt)"
  npm ci --no-audit --no-fund
fi

if ! python3 -c "import selenium, pytest" 2>/dev/null; then
  step "pip install selenium pytest (tests/e2e/requirements.txt)"
  python3 -m pip install --quiet -r tests/e2e/requirements.txt
fi

if [ -f Cargo.lock ]; then
  cargo fetch --locked >/dev/null
fi
echo "setup: all tools present"
