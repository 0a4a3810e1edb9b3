#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# End-to-end test of ompl_replan_benchmark: results files, the OMPL log read by OMPL's own
# ompl_benchmark_statistics into SQLite, --jobs and --shard/--merge giving the same episodes, bad scenario files
# rejected with the file and line, and hostile command lines and outputs (of the tool and, when they were built
# beside it, of demo_replanning and demo_planning) refused before any episode runs.
set -euo pipefail
tool=$1
scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$tool" "$scenario" --replanners FromScratch --episodes 4 --jobs 1 --out "$work/a" --quiet >/dev/null
for f in results.json results.csv point3d_simple.log; do [ -s "$work/a/$f" ] || fail "missing $f"; done
[ "$(tail -n +2 "$work/a/results.csv" | wc -l)" = 4 ] || fail "results.csv should have 4 rows"
for column in obstruction_to_path_time_max min_separation ssm_violation_time max_speed_near_human escapes; do
    grep -q "\"$column\"" "$work/a/results.json" || fail "results.json lacks $column"
    head -1 "$work/a/results.csv" | grep -q "$column" || fail "results.csv lacks $column"
done
# No person in point3d_simple: no separation (JSON null, CSV inf), no violation.
grep -q '"min_separation": null' "$work/a/results.json" || fail "min_separation without people should be null"

# OMPL's tool builds its database from our log; the runs table holds our metrics.
ompl_benchmark_statistics "$work/a/point3d_simple.log" -d "$work/a.db" >/dev/null
runs=$(sqlite3 "$work/a.db" "SELECT COUNT(*) FROM runs;")
[ "$runs" = 4 ] || fail "database has $runs runs, expected 4"
planner=$(sqlite3 "$work/a.db" "SELECT name FROM plannerConfigs;")
[ "$planner" = FromScratch ] || fail "planner name '$planner'"
solved=$(sqlite3 "$work/a.db" "SELECT SUM(solved) FROM runs;")
csv_solved=$(tail -n +2 "$work/a/results.csv" | awk -F, '{s += $5} END {print s}')
[ "$solved" = "$csv_solved" ] || fail "solved $solved in the database, $csv_solved in the CSV"
sqlite3 "$work/a.db" "SELECT replan_calls, execution_time, traversed_length FROM runs;" | grep -q '|' ||
    fail "metric columns missing from the runs table"

# Same episodes with --jobs 2, and as two shards merged (wall-clock columns left out of the comparison).
strip() { python3 "$(dirname "$0")/exact_columns.py" "$1"; }
"$tool" "$scenario" --replanners FromScratch --episodes 4 --jobs 2 --out "$work/b" --quiet >/dev/null
diff <(strip "$work/a/results.csv") <(strip "$work/b/results.csv") || fail "--jobs 2 differs from --jobs 1"
"$tool" "$scenario" --replanners FromScratch --episodes 4 --shard 1/2 --out "$work/s1" --quiet >/dev/null
"$tool" "$scenario" --replanners FromScratch --episodes 4 --shard 2/2 --out "$work/s2" --quiet >/dev/null
"$tool" --merge "$work/s1" "$work/s2" --out "$work/m" >/dev/null
diff <(strip "$work/a/results.csv") <(strip "$work/m/results.csv") || fail "merged shards differ from one run"

# Bad input: the error names the file and the line.
printf 'name: bad\nrobot: {point: {dimension: 3, radius: 0.05, lower: [0], upper: [1]}}\nstart: [0.5, 0.5]\ngoal: [0.9, 0.9, 0.9]\nreplanners: [FromScratch]\n' >"$work/bad.yaml"
if out=$("$tool" "$work/bad.yaml" 2>&1); then fail "a wrong start dimension was accepted"; fi
echo "$out" | grep -q "bad.yaml:3" || fail "no file:line in '$out'"
printf 'name: bad\nrobot: {point: {dimension: 3, radius: 0.05, lower: [0], upper: [1]}}\nstart: [0.1, 0.1, 0.1]\ngoal: [0.9, 0.9, 0.9]\nreplanners: [NoSuchPlanner]\nextra: 1\n' >"$work/bad2.yaml"
if out=$("$tool" "$work/bad2.yaml" 2>&1); then fail "an unknown key was accepted"; fi
echo "$out" | grep -q "bad2.yaml:6" || fail "no file:line for the unknown key in '$out'"
if out=$("$tool" "$scenario" --budget sometimes 2>&1); then fail "a bad --budget was accepted"; fi
echo "$out" | grep -q "measured or work" || fail "no hint in '$out'"

# A scenario without 'replanners' runs those of --replanners, and is refused without them.
grep -v '^replanners:' "$scenario" >"$work/unlisted.yaml"
"$tool" "$work/unlisted.yaml" --replanners FromScratch --episodes 1 --quiet --out "$work/unlisted" >/dev/null ||
    fail "a scenario without 'replanners' did not run with --replanners"
if out=$("$tool" "$work/unlisted.yaml" --episodes 1 --quiet --out "$work/unlisted2" 2>&1); then
    fail "a scenario without 'replanners' ran without --replanners"
fi
echo "$out" | grep -q "unlisted.yaml: the scenario lists no 'replanners' and no --replanners was given" ||
    fail "no clear error for a scenario without replanners: '$out'"

# Hostile command lines: refused with a non-zero status and an error naming the flag, the value and what is allowed,
# without a crash, a hang or a silent default. The flags not under test keep a refused run short when it is not.
# refused EXPECTED COMMAND...: the command fails within 120 s and its error contains EXPECTED.
refused() {
    local expected=$1 out
    shift
    if out=$(timeout 120 "$@" 2>&1 </dev/null); then fail "'${*:2}' was accepted: $out"; fi
    echo "$out" | grep -qF -- "$expected" || fail "the error for '${*:2}' does not say \"$expected\": $out"
}
quick=(--replanners FromScratch --episodes 1 --quiet --out "$work/refused")
refused "--jobs: 'abc' is not a whole number in [1, 256]" "$tool" "$scenario" "${quick[@]}" --jobs abc
refused "--jobs: '4294967296' is not a whole number in [1, 256]" "$tool" "$scenario" "${quick[@]}" --jobs 4294967296
refused "--jobs: '0' is not a whole number in [1, 256]" "$tool" "$scenario" "${quick[@]}" --jobs 0
no_episodes=(--replanners FromScratch --quiet --out "$work/refused")
refused "--episodes: 'abc' is not a whole number in [1, 100000]" "$tool" "$scenario" "${no_episodes[@]}" --episodes abc
refused "--episodes: '-5' is not a whole number in [1, 100000]" "$tool" "$scenario" "${no_episodes[@]}" --episodes -5
# (Once, the job list of a trillion episodes was built in memory: a limit keeps that from taking the machine, but
# not under AddressSanitizer, which reserves terabytes of address space.)
limit=(bash -c 'ulimit -v 4000000; exec "$@"' -)
# (The check reads all of ldd's output: with pipefail, grep -q quitting at its first match can kill ldd by SIGPIPE.)
if [[ "$(ldd "$tool" 2>/dev/null)" == *libasan* ]]; then limit=(); fi
refused "--episodes: '1000000000000' is not a whole number in [1, 100000]" \
    "${limit[@]}" "$tool" "$scenario" "${no_episodes[@]}" --episodes 1000000000000
refused "--seed: '-7' is not a whole number in [1, 4294967295]" "$tool" "$scenario" "${quick[@]}" --seed -7
refused "--seed: '99999999999999999999' is not a whole number in [1, 4294967295]" "$tool" "$scenario" \
    "${quick[@]}" --seed 99999999999999999999
refused "--seed 4294967295 with 2 episodes: the last episode's seed (seed + episode) 4294967296 is outside" \
    "$tool" "$scenario" "${no_episodes[@]}" --episodes 2 --seed 4294967295
no_replanners=(--episodes 1 --quiet --out "$work/refused")
refused "--replanners: '' has an empty replanner name" "$tool" "$scenario" "${no_replanners[@]}" --replanners ""
refused "--replanners: 'FromScratch,' has an empty replanner name" "$tool" "$scenario" "${no_replanners[@]}" \
    --replanners FromScratch,
refused "--replanners: 'FromScratch' is given twice" "$tool" "$scenario" "${no_replanners[@]}" \
    --replanners FromScratch,FromScratch
for shard in 1/2x 0/2 3/2 1/0 1/10001 a/b 1; do
    refused "--shard: '$shard' is not I/N with 1 <= I <= N <= 10000" "$tool" "$scenario" "${quick[@]}" --shard "$shard"
done
refused "--out: the value is empty" "$tool" "$scenario" "${quick[@]}" --out ""
refused "--merge joins the results of shard folders: --episodes has no effect" "$tool" --merge "$work/s1" \
    --episodes 3 --out "$work/m2"
refused "--merge joins the results of shard folders: a scenario file ($scenario) has no effect" "$tool" "$scenario" \
    --merge "$work/s1" --out "$work/m2"
refused "--merge: episode 0 of point3d_simple with FromScratch is in $work/s1 and in $work/s1" "$tool" \
    --merge "$work/s1" "$work/s1" --out "$work/m3"
# Unknown flags are named.
refused "--bogus" "$tool" "$scenario" "${quick[@]}" --bogus

# Episodes that crash or fail to run: the others' results are written, the tool exits non-zero and names them
# (scenario, replanner, episode, seed and what happened). Episode 1's replay cannot be written (a folder is in the
# way); an episode process of a real-time copy of the scenario is killed while it runs (SIGKILL, as the OOM killer
# does: AddressSanitizer would catch a SIGSEGV and exit with a status instead).
mkdir -p "$work/e/replays/FromScratch_1.csv"
refused "point3d_simple FromScratch episode 1 (seed 2): EpisodeRecorder: cannot write" \
    "$tool" "$scenario" --replanners FromScratch --episodes 3 --record --quiet --out "$work/e"
[ "$(tail -n +2 "$work/e/results.csv" | wc -l)" = 3 ] || fail "an episode's error lost the other episodes' results"
sed 's/clock: simulated/clock: real/' "$scenario" >"$work/real.yaml"
"$tool" "$work/real.yaml" --replanners FromScratch --episodes 1 --quiet --out "$work/k" >"$work/k.out" 2>&1 &
tool_pid=$!
# child_of PID: a child process of PID, from /proc (no procps needed); the fields after "(comm) " are state, ppid.
child_of() {
    local stat line
    for stat in /proc/[0-9]*/stat; do
        { read -r line <"$stat"; } 2>/dev/null || continue
        line=${line##*) }
        line=${line#* }
        if [ "${line%% *}" = "$1" ]; then
            stat=${stat%/stat}
            echo "${stat#/proc/}"
            return
        fi
    done
}
child=
for _ in $(seq 600); do  # the output folder is made after the replanners were checked, before the first episode
    [ -d "$work/k" ] && child=$(child_of "$tool_pid") && [ -n "$child" ] && break
    kill -0 "$tool_pid" 2>/dev/null || break
    sleep 0.1
done
[ -n "$child" ] || fail "no episode process to kill: $(cat "$work/k.out")"
kill -KILL "$child"
if wait "$tool_pid"; then fail "the tool exited with 0 after an episode process crashed: $(cat "$work/k.out")"; fi
grep -qF "point3d_simple FromScratch episode 0 (seed 1): the episode process was killed by signal 9" "$work/k.out" ||
    fail "the crashed episode is not named: $(cat "$work/k.out")"

# Outputs are checked before the first episode: an existing file as --out, a folder under a file, a results file
# that is a folder, a replays folder that is a file.
touch "$work/afile"
refused "--out: cannot create folder $work/afile: a file of that name is in the way" \
    "$tool" "$scenario" --replanners FromScratch --episodes 2 --out "$work/afile"
refused "--out: cannot create folder $work/afile/sub/: Not a directory" \
    "$tool" "$scenario" --replanners FromScratch --episodes 2 --out "$work/afile/sub"
mkdir -p "$work/j/results.json"
refused "--out: cannot write $work/j/results.json: it exists and is not a regular file" \
    "$tool" "$scenario" --replanners FromScratch --episodes 2 --out "$work/j"
mkdir -p "$work/r"
touch "$work/r/replays"
refused "--record: cannot create folder $work/r/replays: a file of that name is in the way" \
    "$tool" "$scenario" --replanners FromScratch --episodes 2 --record --out "$work/r"
for dir in afile/sub j r; do
    if grep -q "episode 1/" <("$tool" "$scenario" --replanners FromScratch --episodes 2 --record --out "$work/$dir" \
        2>&1); then
        fail "an episode ran before the output $work/$dir was refused"
    fi
done
# Scenario names become file names: a name that is a path is refused where it is written; other characters are
# written _ (nothing outside the output folder), the OMPL log is always written, two scenarios with the same (file)
# name are refused.
named() { sed "s|^name: .*|name: \"$1\"|" "$scenario" >"$2"; }
named "a/b" "$work/slash.yaml"
named "../../x" "$work/dots.yaml"
for bad in slash dots; do
    refused "$work/$bad.yaml:2: 'name' must be a file name" "$tool" "$work/$bad.yaml" "${quick[@]}"
done
named "a:b c" "$work/odd.yaml"
named ".hidden" "$work/hidden.yaml"
named "$(printf 'n%.0s' $(seq 300))" "$work/long.yaml"
mkdir -p "$work/deep/er"
"$tool" "$work/odd.yaml" "$work/hidden.yaml" --replanners FromScratch --episodes 1 --quiet --out "$work/deep/er/o" \
    >/dev/null
for log in "$work/deep/er/o/a_b_c/a_b_c.log" "$work/deep/er/o/_hidden/_hidden.log"; do
    [ -s "$log" ] || fail "missing $log: $(find "$work/deep")"
done
[ "$(find "$work/deep" -mindepth 1 -maxdepth 2 | wc -l)" = 2 ] || fail "a name wrote beside --out: $(find "$work/deep")"
"$tool" "$work/long.yaml" --replanners FromScratch --episodes 1 --quiet --out "$work/long" >/dev/null
[ -s "$work/long/$(printf 'n%.0s' $(seq 100)).log" ] || fail "no OMPL log for a 300-character name: $(ls "$work/long")"
named dup "$work/dup1.yaml"
named dup "$work/dup2.yaml"
refused "$work/dup2.yaml: the scenario name 'dup' is that of $work/dup1.yaml" \
    "$tool" "$work/dup1.yaml" "$work/dup2.yaml" --replanners FromScratch --episodes 1 --out "$work/dup"
named a_b_c "$work/underscore.yaml"
refused "$work/underscore.yaml: the scenario name 'a_b_c' is written a_b_c in file names, as 'a:b c' of $work/odd.yaml" \
    "$tool" "$work/odd.yaml" "$work/underscore.yaml" --replanners FromScratch --episodes 1 --out "$work/dup"

# The demos' command lines, when they were built beside the tool.
demos=$(dirname "$tool")
if [ -x "$demos/demo_replanning" ]; then
    demo=("$demos/demo_replanning" --record "$work/demo.csv")
    refused "--seed: 'abc' is not a whole number in [1, 4294967295]" "${demo[@]}" --seed abc
    refused "--seed: '99999999999999999999' is not a whole number in [1, 4294967295]" "${demo[@]}" \
        --seed 99999999999999999999
    refused "--seed: '-7' is not a whole number in [1, 4294967295]" "${demo[@]}" --seed -7
    refused "--delay: 'abc' is not a number in [0, 30]" "${demo[@]}" --delay abc
    refused "--delay: '-1' is not a number in [0, 30]" "${demo[@]}" --delay -1
    refused "--delay: 'nan' is not a number in [0, 30]" "${demo[@]}" --delay nan
    refused "--robot: 'ur10' is not allowed (expected arm, panda, ur5e or iiwa)" "${demo[@]}" --robot ur10
    refused "--replanner: unknown replanner 'Nope' (registered: " "${demo[@]}" --replanner Nope
    refused "--bogus" "${demo[@]}" --bogus
    refused "--record: cannot write '$work/afile/demo.csv'" "${demo[@]}" --record "$work/afile/demo.csv"
    [ ! -e "$work/demo.csv" ] || fail "a refused demo_replanning left its record file"
else
    echo "demo_replanning not built beside the tool: its command line is not checked"
fi
if [ -x "$demos/demo_planning" ]; then
    refused "robot: 'ur10' is not allowed (expected arm or panda)" "$demos/demo_planning" ur10
    refused "--bogus" "$demos/demo_planning" --bogus
else
    echo "demo_planning not built beside the tool: its command line is not checked"
fi
echo "benchmark tool: all checks passed"
