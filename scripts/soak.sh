#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Soak (docs/benchmarks.md, "Soak"): 1,000 episodes across the scenarios with the benchmark tool (work budget), every
# one of which must run to its end, then bench_soak: the real-time manager for MINUTES (default 10) with scene
# updates from another thread at 100 Hz, whose resident memory may grow by at most 5 % from the first tenth of the
# run to the last. Long: run it alone (about an hour on two cores).
#
#   scripts/soak.sh            # the whole soak
#   MINUTES=1 scripts/soak.sh  # a shorter manager run
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${OMPL_REPLAN_BUILD_DIR:-$root/build}
out=${OUT:-$root/results/soak}
"$root/scripts/build.sh" --target ompl_replan_benchmark bench_soak >/dev/null
tool=$build/demos/ompl_replan_benchmark
rm -rf "$out"
mkdir -p "$out"

# scenario, replanners, episodes: 1,000 episodes in all
runs=(
    "point3d_simple FromScratch,DRRT,AnytimeDRRT,DRRTstar,MARS 60"
    "point3d_crossing FromScratch,DRRT,AnytimeDRRT,MARS 50"
    "panda_spawn_on_path FromScratch,DRRT,AnytimeDRRT,MARS 50"
    "arm_person_walkthrough FromScratch,DRRT,AnytimeDRRT,MARS 50"
    "iiwa_spawn_on_path FromScratch,MARS 50"
)
total=0
for run in "${runs[@]}"; do
    read -r scenario replanners episodes <<<"$run"
    count=$(($(tr ',' '\n' <<<"$replanners" | wc -l) * episodes))
    echo "== $scenario: $count episodes ($(date -u +%H:%M:%S))"
    "$tool" "$root/scenarios/$scenario.yaml" --replanners "$replanners" --episodes "$episodes" --budget work \
        --jobs "${OMPL_REPLAN_JOBS:-$(nproc)}" --quiet --out "$out/$scenario" >"$out/$scenario.txt"
    rows=$(($(wc -l <"$out/$scenario/results.csv") - 1))
    [ "$rows" = "$count" ] || { echo "soak: $scenario has $rows results, expected $count" >&2; exit 1; }
    total=$((total + count))
done
echo "soak: $total episodes ran to their end"
"$build/bench/bench_soak" --minutes "${MINUTES:-10}" | tee "$out/manager.txt"
