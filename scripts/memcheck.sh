#!/usr/bin/env bash
# valgrind memcheck over CYCLES importer sessions (instantiate -> setup ->
# init -> steps -> get/set -> get/set/serialize/deserialize state -> free
# states -> terminate -> free), each a Co-Simulation session and a Model
# Exchange one (instantiate ME -> init -> Event Mode -> Continuous-Time
# steps with derivatives and event indicators -> an event -> FMU states ->
# terminate -> free), driven by the ignored test
# `memcheck_cycles` in tests/hardening_memory.rs, then over the suites
# foreign_pointers (bad pointers to every entry point) and me_calls (Model
# Exchange) of tests/fmi/, by a module filter. Fails on any memcheck error
# or on a definite or indirect leak.
#
#   scripts/memcheck.sh [CYCLES]     (default 10000; CI passes e.g. 200)
#
# Builds with `cargo test --profile fast-release` (release code without
# LTO) into CARGO_TARGET_DIR (default target); --workspace: the features of
# scripts/test.sh's build, whose artefacts it reuses.
set -euo pipefail
cd "$(dirname "$0")/.."

cycles="${1:-10000}"

# Installing belongs to the set-up (.ci/run, README), not to a test.
if ! command -v valgrind >/dev/null 2>&1; then
    echo "memcheck: valgrind is not installed (Debian: apt-get install valgrind)" >&2
    exit 1
fi

# The test executable of the test target NAME (tests/NAME.rs or
# tests/NAME/main.rs; built here if needed).
test_exe() {
    local exe
    exe=$(cargo test --workspace --profile fast-release --test "$1" --no-run --message-format=json 2>/dev/null \
        | grep "\"name\":\"$1\"" \
        | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
    if [ -z "$exe" ] || [ ! -x "$exe" ]; then
        echo "memcheck: could not build the test target $1" >&2
        cargo test --workspace --profile fast-release --test "$1" --no-run >&2
        exit 1
    fi
    echo "$exe"
}

# memcheck EXE ARGS...: runs one test executable under valgrind, prints the
# summary, and on failure the log.
memcheck() {
    local log status=0
    log=$(mktemp)
    valgrind \
        --tool=memcheck \
        --leak-check=full \
        --show-leak-kinds=definite,indirect \
        --errors-for-leak-kinds=definite,indirect \
        --error-exitcode=1 \
        --track-origins=yes \
        --suppressions=scripts/memcheck.supp \
        --log-file="$log" \
        "$@" || status=$?
    grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|in use at exit" "$log" | sed 's/^==[0-9]*== *//'
    if [ "$status" -ne 0 ]; then
        echo "--- valgrind log ---"
        cat "$log"
    fi
    rm -f "$log"
    return "$status"
}

exe=$(test_exe hardening_memory)
echo "memcheck: $cycles cycles of $exe"
start=$(date +%s)
status=0
SMA_MEMCHECK_CYCLES="$cycles" memcheck "$exe" --ignored --exact memcheck_cycles --test-threads=1 || status=$?
end=$(date +%s)
echo "memcheck: $cycles cycles in $((end - start)) s, valgrind exit $status"
if [ "$status" -ne 0 ]; then
    exit "$status"
fi

# NULL, foreign and freed pointers to every entry point: a dereference of
# one would be an invalid read here.
exe=$(test_exe fmi)
echo "memcheck: $exe foreign_pointers::"
status=0
memcheck "$exe" foreign_pointers:: --test-threads=1 || status=$?
echo "memcheck: foreign pointers, valgrind exit $status"
if [ "$status" -ne 0 ]; then
    exit "$status"
fi

# Model Exchange life cycles: the ME state machine, bad calls, FMU states.
echo "memcheck: $exe me_calls::"
status=0
memcheck "$exe" me_calls:: --test-threads=1 || status=$?
echo "memcheck: model exchange, valgrind exit $status"
if [ "$status" -ne 0 ]; then
    exit "$status"
fi

# The FMI 3.0 functions: state machines, bad calls, foreign pointers, the
# paper protocol against the 2.0 functions (fmi3/tests/fmi3/).
exe=$(test_exe fmi3)
echo "memcheck: $exe (FMI 3.0)"
status=0
memcheck "$exe" --test-threads=1 || status=$?
echo "memcheck: FMI 3.0, valgrind exit $status"
exit "$status"
