#!/usr/bin/env bash
# Runs every test layer: formatting, clippy (native and wasm32), native tests, the core's tests in
# a browser worker, the page's tests in a browser page, and the browser end-to-end test.
# Installs what is missing first. Ends with one summary line: 'total: N passed, M failed'.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || { echo "setup failed"; echo "total: 0 passed, 1 failed"; exit 1; }
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"
export CHROMEDRIVER=/usr/bin/chromedriver
# wasm-bindgen-test-runner allows 20 s for a whole test binary by default; the core's suite in one
# browser worker now takes about that (the iterative and spectral tests, the wide presets).
export WASM_BINDGEN_TEST_TIMEOUT=${WASM_BINDGEN_TEST_TIMEOUT:-180}
unset RUSTFLAGS  # it would silently replace .cargo/config.toml's rustflags
LOGS=target/test-logs
mkdir -p "$LOGS"
passed=0 failed=0 broken=()

# layer NAME COMMAND...: runs it, counts the tests it reports, records a failure of the layer.
layer() {
  local name=$1; shift
  printf '\n===== %s: %s\n' "$name" "$*"
  local start=$SECONDS
  "$@" 2>&1 | tee "$LOGS/$name.log"
  local rc=${PIPESTATUS[0]}
  local p f
  p=$(grep -hoE '(test result: (ok|FAILED)\. |=+ ([0-9]+ failed, )?|links: |sweep: )[0-9]+ passed' "$LOGS/$name.log" | grep -oE '[0-9]+ passed' | grep -oE '[0-9]+' | awk '{s+=$1} END {print s+0}')
  f=$(grep -hoE '[0-9]+ failed' "$LOGS/$name.log" | grep -oE '[0-9]+' | awk '{s+=$1} END {print s+0}')
  passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
  if [ "$rc" -ne 0 ]; then
    broken+=("$name")
    [ "${f:-0}" -eq 0 ] && failed=$((failed + 1))
  fi
  echo "----- $name: exit $rc, $((SECONDS - start)) s"
}

layer fmt cargo fmt --all -- --check
layer links python3 scripts/check_links.py
layer clippy-native cargo clippy --workspace --all-targets --locked -- -D warnings
layer clippy-wasm cargo clippy --workspace --all-targets --locked --target wasm32-unknown-unknown --no-default-features -- -D warnings
layer native cargo test --workspace --locked
layer sweep bash scripts/sweep_check.sh
layer wasm-worker cargo test --locked --target wasm32-unknown-unknown --no-default-features -p stokesbed
layer wasm-page cargo test --locked --target wasm32-unknown-unknown -p stokesbed-web
layer page-build trunk build --release
layer e2e python3 -m pytest tests/e2e -v -p no:cacheprovider

echo
if [ ${#broken[@]} -gt 0 ]; then
  echo "failed layers: ${broken[*]}"
fi
echo "total: $passed passed, $failed failed"
[ ${#broken[@]} -eq 0 ]
