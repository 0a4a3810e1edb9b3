#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets of fuzz/ and runs each for SECONDS (default 60) on a corpus seeded with the shipped
# robot files and scenarios, and (fuzz_command_line) the benchmark tool's command lines of fuzz/seeds/command_line.
# A crash, a sanitizer report, an exception other than ompl_replan::Exception, a hang (-timeout) or runaway memory
# (-rss_limit_mb) fails the script and leaves the input in BUILD/findings/.
#
#   scripts/fuzz.sh                            # instrumented library (clang, ASan + UBSan) in build-fuzz/, 60 s each
#   scripts/fuzz.sh 600 fuzz_urdf              # one target for ten minutes (fuzz_urdf, fuzz_scenario,
#                                              # fuzz_command_line)
#   scripts/fuzz.sh --installed install 60     # against an installed ompl_replan, targets alone instrumented (CI)
#
# docs/fuzzing.md says what each mode finds and how to fuzz for longer.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
installed=
if [ "${1:-}" = --installed ]; then
    installed=$(cd "${2:?--installed needs the install prefix}" && pwd)
    shift 2
fi
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_urdf fuzz_scenario fuzz_command_line)
robots=${OMPL_REPLAN_ROBOTS_DIR:-$root/../shared/robots}

if [ -n "$installed" ]; then
    build=${OMPL_REPLAN_FUZZ_BUILD_DIR:-$root/build-fuzz-installed}
    cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_PREFIX_PATH="$installed" >/dev/null
    cmake --build "$build" -j "${OMPL_REPLAN_JOBS:-$(nproc)}" --target "${targets[@]}"
    binaries=$build
else
    build=${OMPL_REPLAN_FUZZ_BUILD_DIR:-$root/build-fuzz}
    OMPL_REPLAN_BUILD_DIR=$build OMPL_REPLAN_BUILD_TYPE=RelWithDebInfo \
        OMPL_REPLAN_CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DOMPL_REPLAN_BUILD_FUZZERS=ON
        -DOMPL_REPLAN_SANITIZE=address,undefined -DOMPL_REPLAN_BUILD_TESTS=OFF -DOMPL_REPLAN_BUILD_DEMOS=OFF
        -DOMPL_REPLAN_BUILD_BENCHMARKS=OFF -DOMPL_REPLAN_BUILD_DOCS=OFF" \
        "$root/scripts/build.sh" --target "${targets[@]}"
    binaries=$build/fuzz
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$root/fuzz/lsan.supp  # urdfdom's own leak on a tree it cannot build
mkdir -p "$build/findings"
status=0
for target in "${targets[@]}"; do
    corpus=$build/corpus/$target
    mkdir -p "$corpus"
    case $target in
        fuzz_urdf) seeds=("$root/data/urdf" "$root/tests/resources/robot" "$robots") ;;
        fuzz_scenario) seeds=("$root/scenarios") ;;
        fuzz_command_line) seeds=("$root/fuzz/seeds/command_line") ;;  # one word a line
        *) echo "fuzz.sh: unknown target '$target' (fuzz_urdf, fuzz_scenario, fuzz_command_line)" >&2; exit 2 ;;
    esac
    # Seeds: the shipped files of the target's kind (the corpus folder keeps what earlier runs found).
    for dir in "${seeds[@]}"; do
        [ -d "$dir" ] || continue
        find "$dir" -type f \( -name '*.urdf' -o -name '*.yaml' -o -name '*.args' \) -size -256k \
            -exec cp -n {} "$corpus/" \;
    done
    echo "== $target: $seconds s, corpus of $(find "$corpus" -type f | wc -l) inputs"
    log=$build/findings/$target.log
    (cd "$build/findings" &&
        "$binaries/$target" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
            -print_final_stats=1 -artifact_prefix="$build/findings/$target-" 2>"$log") ||
        { status=1; echo "FAIL: $target found a problem:"; grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -20; }
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$log" || true
done
exit $status
