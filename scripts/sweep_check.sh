#!/usr/bin/env bash
# The sweep layer: a 2 × 2 sweep of the sedimentation preset (20 spheres, t ≤ 2) through GNU
# parallel, then `stokesbed map`; checks the points, map.json and map.png, a restart that skips
# every finished point, and the Slurm script. Ends with 'sweep: N passed, M failed'.
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
passed=0 failed=0
check() {  # check NAME COMMAND...: one named check
  if "$@"; then echo "ok   $1"; passed=$((passed + 1)); else echo "FAIL $1"; failed=$((failed + 1)); fi
}
finish() { echo "sweep: $passed passed, $failed failed"; [ "$failed" -eq 0 ]; }

# The CLI binary the native tests build (cargo test builds a package's binaries for its
# integration tests): right after the native layer this is a no-op; `cargo build` with other
# features or profiles would compile the core again.
cargo test --workspace --locked --no-run --quiet || { failed=1; finish; exit 1; }
BIN="$PWD/target/debug/stokesbed"
command -v parallel >/dev/null || { echo "GNU parallel missing (scripts/setup.sh installs it)"; failed=1; finish; exit 1; }
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
SWEEP=(sweep sedimentation --set mobile.random.count=20 --grid st=1,10 --grid gas.u=0,0.3 --seeds 1 --until 2 --out "$DIR")

jobs_lines() { [ "$("$BIN" "${SWEEP[@]}" --jobs | tee "$DIR/lines" | wc -l)" -eq 4 ]; }
through_parallel() { parallel -j 2 --halt now,fail=1 < "$DIR/lines" > "$DIR/parallel.log" 2>&1; }
four_summaries() { [ "$(ls "$DIR"/points/*/summary.json | wc -l)" -eq 4 ]; }
map_runs() { "$BIN" map "$DIR" 2> "$DIR/map.log"; }
map_records_its_sweep() {  # the scene and shared --sets a reader loads a point with
  python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); assert m["scene"] == "sedimentation" and m["sets"] == [["mobile.random.count", "20"]] and m["seeds"] == 1 and m["until"] == 2, {k: m.get(k) for k in ["scene", "sets", "seeds", "until"]}' "$DIR/map.json"
}
map_has_four_points() {
  python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); assert len(m["points"]) == 4, m; assert [a["key"] for a in m["axes"]] == ["st", "gas.u"]; assert all(p["seeds"] == 1 and p["label"] for p in m["points"]), m' "$DIR/map.json"
}
# Every run's summary.json carries a regime (stokesbed run), so no point is unclassified.
map_has_real_labels() {
  python3 -c 'import json,sys; L={"packed","settling","homogeneous","bubbling","slugging","channeling","spouting","transport","agglomerated"}; m=json.load(open(sys.argv[1])); assert all(p["label"] in L and 0 < p["agreement"] <= 1 for p in m["points"]), m' "$DIR/map.json"
}
map_png_exists() { [ -s "$DIR/map.png" ] && [ -s "$DIR/map.csv" ]; }
restart_skips_finished() { [ -z "$("$BIN" "${SWEEP[@]}" --jobs)" ]; }
slurm_script() {
  rm "$DIR/points/st=10,gas.u=0.3,seed=1/summary.json"
  "$BIN" "${SWEEP[@]}" --slurm 2>/dev/null && grep -q '^#SBATCH --array=0-0$' "$DIR/sweep.slurm" && [ "$(wc -l < "$DIR/jobs.txt")" -eq 1 ]
}
bad_point_refused() {
  local out
  if out=$("$BIN" sweep sedimentation --grid st=1,1e300 --until 2 --out "$DIR/bad" 2>&1); then return 1; fi
  grep -q 'point st=1e300,seed=1' <<< "$out" && [ ! -e "$DIR/bad" ]
}

check jobs_lines
check through_parallel
check four_summaries
check map_runs
check map_has_four_points
check map_has_real_labels
check map_records_its_sweep
check map_png_exists
check restart_skips_finished
check slurm_script
check bad_point_refused
finish
