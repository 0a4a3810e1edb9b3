#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs one benchmark command with the binaries of several revisions, in turn, round after round, so that the
# versions share the machine's slow and fast minutes (shared VMs change speed by a factor of two within an hour:
# compare the versions of one run, not runs of different hours). Each revision is built in a worktree of its own
# under the output folder (ccache makes the second build cheap); the command runs in that worktree's root, with
# $RUN_OUT set to a fresh folder for its files (give it to the benchmark tool's --out), and its output is kept in
# <out>/<revision>/round<k>.txt. Committed revisions only (HEAD is the last commit, not the working tree);
# scenario files that an older revision lacks can be named by absolute path.
#
#   scripts/side_by_side.sh --target bench_collision eae99ed HEAD -- \
#       build/bench/bench_collision --benchmark_filter='BM_IsValidFast/10$'
#   scripts/side_by_side.sh --rounds 2 --target ompl_replan_benchmark 0b96daa HEAD -- \
#       build/demos/ompl_replan_benchmark "$PWD/scenarios/panda_spawn_on_path.yaml" --replanners FromScratch \
#       --episodes 30 --budget measured --jobs 1 --quiet --out '$RUN_OUT'
#
# Options: --rounds N (default 3), --target T (repeatable; the build targets the command needs, default all),
# --out DIR (default results/side_by_side). A '$RUN_OUT' in the command, quoted so that the shell leaves it, is
# replaced by each run's folder. Exit status: 2 for a refused command line, else that of the first failing step.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rounds=3
out=$root/results/side_by_side
targets=()
usage() {
    awk 'NR > 2 && /^#/ { sub(/^# ?/, ""); print; next } NR > 2 { exit }' "$0" >&2
    exit 2
}
while [ $# -gt 0 ]; do
    case $1 in
    --rounds)
        [ $# -ge 2 ] && [[ $2 =~ ^[1-9][0-9]*$ ]] || { echo "--rounds needs a positive integer" >&2; exit 2; }
        rounds=$2; shift 2 ;;
    --target)
        [ $# -ge 2 ] || { echo "--target needs a build target" >&2; exit 2; }
        targets+=(--target "$2"); shift 2 ;;
    --out)
        [ $# -ge 2 ] || { echo "--out needs a folder" >&2; exit 2; }
        out=$(realpath -m "$2"); shift 2 ;;
    -h | --help) usage ;;
    --) shift; break ;;
    -*) echo "unknown option '$1'" >&2; usage ;;
    *) break ;;
    esac
done
revisions=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do revisions+=("$1"); shift; done
[ $# -gt 0 ] && shift
command=("$@")
[ ${#revisions[@]} -ge 1 ] || { echo "no revision given" >&2; usage; }
[ ${#command[@]} -ge 1 ] || { echo "no command given after --" >&2; usage; }

# The project finds the robot models in ../shared beside its source tree: the worktrees get the same.
mkdir -p "$out/worktrees"
if [ -d "$root/../shared" ] && [ ! -e "$out/worktrees/shared" ]; then
    ln -s "$(realpath "$root/../shared")" "$out/worktrees/shared"
fi
declare -A tree name
for rev in "${revisions[@]}"; do
    name[$rev]=${rev//[^A-Za-z0-9._-]/_}
    commit=$(git -C "$root" rev-parse --verify --quiet "$rev^{commit}") ||
        { echo "'$rev' is not a revision of $root" >&2; exit 2; }
    dir=$out/worktrees/${commit:0:12}
    if [ ! -d "$dir" ]; then
        git -C "$root" worktree add --detach --force "$dir" "$commit" >/dev/null
    fi
    echo "== building $rev (${commit:0:12}) in $dir" >&2
    # ccache reuses the objects of the other worktrees when paths below base_dir are taken as relative.
    CCACHE_BASEDIR=${CCACHE_BASEDIR:-$out/worktrees} OMPL_REPLAN_JOBS=${OMPL_REPLAN_JOBS:-2} "$dir/scripts/build.sh" "${targets[@]}" >"$dir.build.log" 2>&1 ||
        { echo "the build of $rev failed: $dir.build.log" >&2; exit 1; }
    tree[$rev]=$dir
done

for ((k = 1; k <= rounds; ++k)); do
    for rev in "${revisions[@]}"; do
        run_out=$out/${name[$rev]}/round$k
        rm -rf "$run_out"
        mkdir -p "$run_out"
        args=()
        for word in "${command[@]}"; do args+=("${word//\$RUN_OUT/$run_out}"); done
        echo "== round $k, $rev ($(date -u +%H:%M:%S) UTC, load $(cut -d' ' -f1 /proc/loadavg))"
        (cd "${tree[$rev]}" && RUN_OUT=$run_out "${args[@]}") 2>&1 | tee "$out/${name[$rev]}/round$k.txt"
    done
done
echo "outputs in $out (remove the worktrees with: git worktree remove --force DIR)" >&2
