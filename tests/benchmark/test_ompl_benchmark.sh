#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# OMPL's own pipeline end to end, as an OMPL user runs it (docs/omplTools.md): every registered replanner and one
# from a plugin in ompl::tools::Benchmark (demo_ompl_benchmark), the log read by Debian's ompl_benchmark_statistics
# into SQLite, and the database queried for every planner's runs and its progress properties.
#
#   test_ompl_benchmark.sh DEMO PLUGIN.so REPLANNER_OF_THE_PLUGIN
set -euo pipefail
demo=$1
plugin=$2
plugin_replanner=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
runs=2

"$demo" --plugin "$plugin" --runs $runs --time 0.3 --log "$work/arm.log" >"$work/out.txt" ||
    fail "demo_ompl_benchmark failed: $(cat "$work/out.txt")"
ompl_benchmark_statistics "$work/arm.log" -d "$work/arm.db" >"$work/stats.txt" 2>&1 ||
    fail "ompl_benchmark_statistics cannot load the log: $(tail -n 5 "$work/stats.txt")"
query() { sqlite3 "$work/arm.db" "$1"; }

# Every replanner (the registered ones, listed by --help, and the plugin's) has its runs, solved.
planners=$("$demo" --plugin "$plugin" --help | sed -n 's/^Replanners://p')
[ -n "$planners" ] || fail "--help lists no replanners"
echo "$planners" | grep -qw "$plugin_replanner" || fail "--help does not list the plugin's replanner"
for name in $planners; do
    n=$(query "SELECT COUNT(*) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id
               WHERE plannerConfigs.name = 'geometric_$name' AND runs.solved = 1")
    [ "$n" = $runs ] || fail "geometric_$name: $n solved runs in the database, expected $runs"
done

# The replanners' own properties are columns of the runs and progress tables, with values.
for column in replans tree_size graph_nodes sub_searches best_cost; do
    n=$(query "SELECT COUNT($column) FROM runs")
    [ "$n" -gt 0 ] || fail "runs.$column has no values"
done
for column in replans best_cost iterations; do
    query "PRAGMA table_info(progress)" | cut -d'|' -f2 | grep -qx "$column" || fail "no progress column $column"
done
# DRRT* improves until the limit: Benchmark samples its progress while it runs.
n=$(query "SELECT COUNT(*) FROM progress JOIN runs ON progress.runid = runs.id
           JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id
           WHERE plannerConfigs.name = 'geometric_DRRTstar' AND progress.best_cost IS NOT NULL")
[ "$n" -gt 0 ] || fail "no progress samples of DRRTstar's best cost"

# A parameterised replanner is its own planner configuration; bad arguments are refused with the flag.
"$demo" --replanner MPRRT:inner_planner=RRTConnect --runs 1 --time 0.1 --log "$work/p.log" >/dev/null
grep -q "^geometric_MPRRT\[inner_planner=RRTConnect\]$" "$work/p.log" || fail "the configuration's name is not logged"
for bad in "--runs 0" "--runs abc" "--time -1" "--seed 0" "--seed 99999999999999999999" "--robot ur10" \
    "--replanner Nope" "--ompl-planner Nope" "--plugin $work/missing.so" "--bogus"; do
    # shellcheck disable=SC2086
    if out=$("$demo" $bad --log "$work/bad.log" 2>&1); then fail "'$bad' was accepted"; fi
    status=0; "$demo" $bad --log "$work/bad.log" >/dev/null 2>&1 || status=$?
    [ $status = 2 ] || fail "'$bad' exits with $status, not 2"
    value=${bad#* }
    echo "$out" | grep -q -- "${bad%% *}" || fail "the error for '$bad' does not name the flag: $out"
    echo "$out" | grep -q -- "$value" || fail "the error for '$bad' does not name the value: $out"
done
echo "OK: $(echo "$planners" | wc -w) replanners through Benchmark and ompl_benchmark_statistics"
