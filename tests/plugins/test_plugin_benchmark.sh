#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# A replanner from a plugin through ompl_replan_benchmark, as a researcher runs it: --plugin with --replanners, a
# scenario's plugins: key (relative to the scenario file), --help listing the plugin's replanner, and bad plugins
# rejected with the file (and for a scenario, its line and key).
set -euo pipefail
tool=$1
plugin=$2
scenario=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The episode succeeded (column success) with the plugin's replanner (column replanner).
check_results() {
    [ -s "$1/results.csv" ] || fail "missing $1/results.csv"
    [ "$(tail -n +2 "$1/results.csv" | awk -F, '$2 == "StraightLineFirst" && $5 == 1' | wc -l)" = 1 ] ||
        fail "no successful StraightLineFirst episode in $1/results.csv: $(cat "$1/results.csv")"
}

"$tool" "$scenario" --plugin "$plugin" --replanners StraightLineFirst --episodes 1 --out "$work/a" --quiet >/dev/null
check_results "$work/a"
grep -q StraightLineFirst "$work/a/point3d_simple.log" || fail "the OMPL log does not name the replanner"

# plugins: in a scenario, relative to its folder; the same plugin given twice is harmless, another file with the
# same replanner is not.
mkdir -p "$work/s/lib"
cp "$plugin" "$work/s/lib/example.so"
sed -e '/^replanners:/d' -e 's/^name: .*/name: with_plugin/' "$scenario" >"$work/s/with_plugin.yaml"
printf 'plugins: [lib/example.so, lib/example.so]\nreplanners: [StraightLineFirst]\n' >>"$work/s/with_plugin.yaml"
"$tool" "$work/s/with_plugin.yaml" --episodes 1 --out "$work/b" --quiet >/dev/null
check_results "$work/b"
if out=$("$tool" "$work/s/with_plugin.yaml" --plugin "$plugin" 2>&1); then fail "a replanner registered twice"; fi
echo "$out" | grep -q "with_plugin.yaml:[0-9]*: 'plugins'.*'StraightLineFirst' is registered already" ||
    fail "no file:line:key for the clash in '$out'"

"$tool" --plugin "$plugin" --help | grep -q StraightLineFirst || fail "--help does not list the plugin's replanner"

# Bad plugins: the error names the file; in a scenario also the line and the key.
printf 'name: bad\nrobot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [1, 1, 1]}}\nstart: [0.1, 0.1, 0.1]\ngoal: [0.9, 0.9, 0.9]\nplugins:\n  - missing.so\nreplanners: [StraightLineFirst]\n' >"$work/bad.yaml"
if out=$("$tool" "$work/bad.yaml" 2>&1); then fail "a missing plugin was accepted"; fi
echo "$out" | grep -q "bad.yaml:6: 'plugins'.*$work/missing.so.*no such file" || fail "no file:line:key in '$out'"
for bad in /no/such/plugin.so "$work" "$work/bad.yaml"; do
    if out=$("$tool" "$scenario" --plugin "$bad" 2>&1); then fail "plugin '$bad' was accepted"; fi
    echo "$out" | grep -q "plugin '$bad'" || fail "the error does not name '$bad': '$out'"
done
# Without the plugin, its replanner is unknown, and the error lists the registered ones.
if out=$("$tool" "$scenario" --replanners StraightLineFirst 2>&1); then fail "an unknown replanner was accepted"; fi
echo "$out" | grep -q "unknown replanner 'StraightLineFirst'.*FromScratch" || fail "no list of names in '$out'"
echo "plugin benchmark: all checks passed"
