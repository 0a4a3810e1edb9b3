#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# A sweep in shards run by GNU parallel, as docs/sweeps.md shows: three shards of the same episodes, in parallel
# jobs, merged, give the episodes of a single run (work budget: the values are exact; wall-clock columns aside).
set -euo pipefail
tool=$1
scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
common=(--replanners FromScratch,DRRT --episodes 5 --budget work --quiet)

"$tool" "$scenario" "${common[@]}" --out "$work/single" >/dev/null
parallel --will-cite --jobs 3 --halt now,fail=1 "$tool" "$scenario" "${common[@]}" --shard {}/3 --out "$work/shard{}" \
    ::: 1 2 3 >/dev/null || fail "a shard failed"
"$tool" --merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged" >/dev/null

exact() { python3 "$(dirname "$0")/exact_columns.py" "$1"; }
[ "$(tail -n +2 "$work/single/results.csv" | wc -l)" = 10 ] || fail "the single run has not 10 episodes"
diff <(exact "$work/single/results.csv") <(exact "$work/merged/results.csv") ||
    fail "three shards through GNU parallel, merged, differ from one run"
for i in 1 2 3; do
    n=$(tail -n +2 "$work/shard$i/results.csv" | wc -l)
    [ "$n" -gt 0 ] && [ "$n" -lt 10 ] || fail "shard $i has $n episodes"
done
echo "sweep: 3 shards through GNU parallel merge to the single run"
