#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# demo_replanning's promises (README, "Run the demo"):
#   reproducible  two runs of the same command line (work budget and simulated clock, the defaults) print the same
#                 lines, on stdout and stderr, and reach the goal
#   robot NAME    --robot NAME reaches the goal, with replanning on the way
#   bad-parameter a parameter the replanner does not have is refused before the episode (exit 2), naming it and
#                 listing the replanner's parameters
#
#   test_demo_replanning.sh DEMO reproducible|robot NAME|bad-parameter
set -euo pipefail
demo=$1
mode=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Runs the demo with the replay in $work/demo.csv, its stdout and stderr in $work/$1.out; returns its exit status.
run() {
    local name=$1
    shift
    "$demo" --record "$work/demo.csv" "$@" >"$work/$name.out" 2>&1
}
reached() {
    grep -q "goal reached$" "$work/$1.out" || fail "$1: the goal is not reached: $(tail -n 4 "$work/$1.out")"
    grep -q "^result: goal reached" "$work/$1.out" || fail "$1: no result line: $(tail -n 4 "$work/$1.out")"
    grep -q "obstruction$" "$work/$1.out" || fail "$1: no obstruction, so no replanning: $(cat "$work/$1.out")"
    grep -q "replan finished: NEW_PATH" "$work/$1.out" || fail "$1: no new path: $(cat "$work/$1.out")"
    [ -s "$work/demo.csv" ] || fail "$1: no replay written"
}

case $mode in
reproducible)
    args=(--seed 3 --replanner MARS)
    run first "${args[@]}" || fail "the first run exited with $?: $(tail -n 4 "$work/first.out")"
    reached first
    run second "${args[@]}" || fail "the second run exited with $?: $(tail -n 4 "$work/second.out")"
    diff "$work/first.out" "$work/second.out" >"$work/diff" || fail "two runs of ${args[*]} differ: $(head -n 20 "$work/diff")"
    head -n 1 "$work/first.out" | grep -q "work budget" || fail "not the work budget: $(head -n 1 "$work/first.out")"
    ;;
robot)
    run "$3" --robot "$3" --seed 3 --replanner MARS || fail "--robot $3 exited with $?: $(tail -n 4 "$work/$3.out")"
    reached "$3"
    head -n 1 "$work/$3.out" | grep -q "joints), replanner MARS" || fail "header: $(head -n 1 "$work/$3.out")"
    ;;
bad-parameter)
    status=0
    run bad --replanner "MARS:range=0.5;bogus=1" || status=$?
    [ "$status" = 2 ] || fail "exit status $status for an unknown parameter, expected 2: $(cat "$work/bad.out")"
    grep -q "^demo_replanning: --replanner: planner MARS has no parameter 'bogus'; its parameters: .*range" \
        "$work/bad.out" || fail "the message does not name the parameter and list MARS's: $(cat "$work/bad.out")"
    [ ! -e "$work/demo.csv" ] || fail "a refused run left its replay file"
    status=0
    run value --replanner "MARS:range=abc" || status=$?
    [ "$status" = 2 ] || fail "exit status $status for a bad value, expected 2: $(cat "$work/value.out")"
    grep -q "rejected the value 'abc' of parameter 'range'" "$work/value.out" || fail "$(cat "$work/value.out")"
    ;;
*)
    fail "unknown mode $mode"
    ;;
esac
echo "demo_replanning $mode${3:+ $3}: passed"
