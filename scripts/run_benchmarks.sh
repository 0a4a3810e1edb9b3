#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduces the episode tables and plots of docs/benchmarks.md: every scenario of scenarios/ with every registered
# replanner, on the simulated clock with the measured (wall-clock) budget, so that replanning times are real, or
# with BUDGET=work the work budget (collision checks), whose episodes give the same results on any machine and
# under any load (but MPRRT's, whose threads share the budget).
# MPRRT plans with several threads: its episodes run one at a time, the others two at a time; the two folders are
# then merged. Writes results/benchmarks/<scenario>/ (results.json, .csv, OMPL log, PNG plots, tables.md), with the
# replay of every episode in its two_jobs/replays/ and one_job/replays/, and the episodes' OMPL and manager warnings
# (budget overruns, long stretches without a termination check, dropped paths) in warnings.log.
#
#   scripts/run_benchmarks.sh                      # the whole suite (about 40 minutes on two cores)
#   scripts/run_benchmarks.sh point3d_simple       # some scenarios
#   EPISODES=10 scripts/run_benchmarks.sh          # fewer episodes (default: as in docs/benchmarks.md)
#   BUDGET=work EPISODES=50 scripts/run_benchmarks.sh   # the episodes of the suite table of docs/benchmarks.md
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${OMPL_REPLAN_BUILD_DIR:-$root/build}
tool=$build/demos/ompl_replan_benchmark
out=${OUT:-$root/results/benchmarks}
budget=${BUDGET:-measured}
case $budget in measured | work) ;; *) echo "BUDGET must be measured or work (got '$budget')" >&2; exit 2 ;; esac
[ -x "$tool" ] || "$root/scripts/build.sh" --target ompl_replan_benchmark

# The two scenes of the replanner comparison get 50 episodes; the rest of the suite 10 (time on two cores).
episodes_for() {
    if [ -n "${EPISODES:-}" ]; then echo "$EPISODES"; return; fi
    case $1 in point3d_simple | panda_spawn_on_path) echo 50 ;; *) echo 10 ;; esac
}

# MPRRT runs over RRTConnect by default; on the 6- and 7-joint arms of these two scenes the reference's inner
# planner, OMPL's RRT, is run beside it (it rarely replans them within 90 ms).
mprrt_for() {
    case $1 in ur5e_spawn_on_path | iiwa_spawn_on_path) echo MPRRT,MPRRT:inner_planner=RRT ;; *) echo MPRRT ;; esac
}

scenarios=("$@")
if [ ${#scenarios[@]} -eq 0 ]; then
    for file in "$root"/scenarios/*.yaml; do scenarios+=("$(basename "$file" .yaml)"); done
fi
for s in "${scenarios[@]}"; do
    n=$(episodes_for "$s")
    dir=$out/$s
    rm -rf "$dir"
    mkdir -p "$dir"
    log=$dir/warnings.log
    echo "== $s: $n episodes per replanner, $budget budget ($(date -u +%H:%M:%S))"
    "$tool" "$root/scenarios/$s.yaml" --budget "$budget" --episodes "$n" --jobs 2 --quiet --record --verbose \
        --replanners FromScratch,DRRT,AnytimeDRRT,DRRTstar,MARS --out "$dir/two_jobs" >/dev/null 2>>"$log" ||
        { tail -n 20 "$log" >&2; exit 1; }
    "$tool" "$root/scenarios/$s.yaml" --budget "$budget" --episodes "$n" --jobs 1 --quiet --record --verbose \
        --replanners "$(mprrt_for "$s")" --out "$dir/one_job" >/dev/null 2>>"$log" || { tail -n 20 "$log" >&2; exit 1; }
    echo "$(grep -c '^Warning' "$log" || true) warnings in $log"
    "$tool" --merge "$dir/two_jobs" "$dir/one_job" --out "$dir"
    /usr/bin/python3 "$root/scripts/plot_results.py" "$dir/results.json" --out "$dir" --table | grep -v '\.png$' \
        >"$dir/tables.md"
    cat "$dir/tables.md"
done
