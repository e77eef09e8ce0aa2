#!/bin/sh
# Build libref.so (libstokes subset + ref_driver.c), write the reference JSONs, run the checks.
# Usage: scripts/reference/run.sh [WORKDIR]   (default /work/ftref; python: $PY or /tmp/refenv/bin/python)
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${1:-/work/ftref}
PY=${PY:-/tmp/refenv/bin/python}
DATA="$HERE/../../tests/core/data/rotation"
[ -f "$WORK/build/libref.so" ] || "$HERE/build.sh" "$WORK"
export REF_LIB="$WORK/build/libref.so"
# libstokes prints "implemented up to" notes for the nmax=100/148 probes; they are harmless.
"$PY" "$HERE/ref.py" "$DATA"/*.case.json --outdir "$DATA" 2> "$WORK/ref.stderr"
"$PY" "$HERE/checks.py" "$DATA"/*.case.json 2>> "$WORK/ref.stderr"
# Check 2: the project's F-level solver on copies of the cases without "rotation"
BIN="$HERE/../../target/release/stokesbed"
[ -x "$BIN" ] || (cd "$HERE/../.." && cargo build --release)
mkdir -p "$WORK/proj"
for f in "$DATA"/*.case.json; do
  n=$(basename "$f" .case.json)
  "$PY" -c "import json,sys; d=json.load(open(sys.argv[1])); d.pop('rotation',None); json.dump(d,open(sys.argv[2],'w'))" "$f" "$WORK/proj/$n.json"
  "$BIN" solve "$WORK/proj/$n.json" > "$WORK/proj/$n.out.json"
  "$PY" "$HERE/compare.py" "$DATA/$n.reference.json" "$WORK/proj/$n.out.json"
done
