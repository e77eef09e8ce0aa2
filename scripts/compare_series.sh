#!/usr/bin/env bash
# Before/after check that a change left the physics alone: runs every preset with two stokesbed
# binaries and compares their series.csv byte for byte.
#
#   scripts/compare_series.sh BASE_BIN NEW_BIN [UNTIL]
#
# BASE_BIN, NEW_BIN: stokesbed CLI binaries (e.g. a release build of the old commit in a git
# worktree, and target/release/stokesbed). UNTIL: simulated time per preset (default 100; all ten
# presets then take about half a minute per binary). Outputs go to $BASE_DIR/NAME (default
# /tmp/base) and $NEW_DIR/NAME (default /tmp/after). Prints `NAME identical` or `NAME different`
# (with the first differing line) per preset; exits 1 if any preset differs or fails to run.
set -euo pipefail

if [ $# -lt 2 ]; then
    echo "usage: $0 BASE_BIN NEW_BIN [UNTIL]" >&2
    exit 2
fi
base_bin=$1
new_bin=$2
until=${3:-100}
base_dir=${BASE_DIR:-/tmp/base}
new_dir=${NEW_DIR:-/tmp/after}

# Preset names: the first word of each line of `stokesbed scenes` before its blank line (the
# prepared starts follow it).
presets=$("$base_bin" scenes | awk 'NF == 0 {exit} {print $1}')
status=0
for name in $presets; do
    for side in base new; do
        if [ $side = base ]; then bin=$base_bin dir=$base_dir/$name; else bin=$new_bin dir=$new_dir/$name; fi
        rm -rf "$dir"
        mkdir -p "$dir"
        if ! "$bin" run "$name" --until "$until" --out "$dir" >"$dir.log" 2>&1; then
            echo "$name failed ($side: see $dir.log)"
            status=1
            continue 2
        fi
    done
    if cmp -s "$base_dir/$name/series.csv" "$new_dir/$name/series.csv"; then
        echo "$name identical"
    else
        echo "$name different"
        cmp "$base_dir/$name/series.csv" "$new_dir/$name/series.csv" | sed 's/^/    /' || true
        status=1
    fi
done
exit $status
