#!/usr/bin/env bash
# The four shipped regime maps: one `stokesbed sweep` each, run through GNU parallel,
# aggregated by `stokesbed map`, copied to assets/maps/<name>/ (map.json, map.csv, map.png).
# Fidelity and cost: assets/maps/README.md.
#
#   scripts/maps.sh [NAME…]     NAME ∈ bubbling slugging spout cohesion (default: all)
#   JOBS=2 UNTIL=500 RUNS=runs/maps BIN=target/release/stokesbed scripts/maps.sh
# TIER=… sets the hydrodynamic tier (default full: scripts/fidelity_labels.py shows the cheaper
# tiers change the labels, assets/maps/README.md); STEPPER=… the stepper (default the presets',
# backward-euler); with STEPPER=thesis-exponential the map goes to assets/maps/<name>-thesis/.
# DT=… sets every run's step instead of the preset's (recorded in map.json's sets): the
# thesis-stepper spout map runs at 0.1, where the preset's 0.025 is for the full R.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
UNTIL=${UNTIL:-500}
TIER=${TIER:-full}
STEPPER=${STEPPER:-backward-euler}
RUNS=${RUNS:-runs/maps}
BIN=${BIN:-target/release/stokesbed}
SEEDS=${SEEDS:-2}
DT=${DT:-}
SUFFIX=""
[ "$STEPPER" = thesis-exponential ] && SUFFIX="-thesis"
[ -x "$BIN" ] || cargo build --release --features analysis
# u* 0–0.6, resolved near the onset of fluidization.
U="0,0.04,0.08,0.12,0.2,0.3,0.45,0.6"

sweep_args() {
  case "$1" in
    bubbling) echo "bubbling --grid gas.u=$U --log-grid st=0.1:1000:8" ;;
    slugging) echo "slugging --grid gas.u=$U --log-grid st=0.1:1000:8" ;;
    spout) echo "spouted-bed --grid gas.u=0.2,0.35,0.5,0.65,0.8,1,1.15,1.3 --grid gas.width=1.5,2.5,3.5,5,6.5,8,10,12" ;;
    cohesion) echo "mixed-cohesive --set cohesion.cohesive.fraction=1 --grid gas.u=$U --grid cohesion.f_max=0,1,2,5,10,20,50,100" ;;
    *) echo "unknown map $1 (bubbling slugging spout cohesion)" >&2; return 1 ;;
  esac
}

names=("$@")
[ ${#names[@]} -gt 0 ] || names=(bubbling slugging spout cohesion)
for name in "${names[@]}"; do
  args=$(sweep_args "$name")
  dir="$RUNS/$name$SUFFIX"
  [ -n "$DT" ] && args="$args --set dt=$DT"
  # shellcheck disable=SC2086
  "$BIN" sweep $args --set "fidelity.hydrodynamics=$TIER" --set "fidelity.stepper=$STEPPER" --seeds "$SEEDS" --until "$UNTIL" --out "$dir" --jobs \
    | parallel -j "$JOBS" --bar
  "$BIN" map "$dir"
  mkdir -p "assets/maps/$name$SUFFIX"
  cp "$dir/map.json" "$dir/map.csv" "$dir/map.png" "assets/maps/$name$SUFFIX/"
done
