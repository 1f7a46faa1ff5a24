#!/usr/bin/env bash
# valgrind memcheck over CYCLES importer sessions (instantiate -> setup ->
# init -> steps -> get/set -> get/set/serialize/deserialize state -> free
# states -> terminate -> free), driven by the ignored test
# `memcheck_cycles` in tests/hardening_memory.rs. Fails on any memcheck
# error or on a definite or indirect leak.
#
#   scripts/memcheck.sh [CYCLES]     (default 10000; CI passes e.g. 200)
#
# Builds with `cargo test --profile fast-release` (release code without
# LTO) into CARGO_TARGET_DIR (default target); --workspace: the features of
# scripts/test.sh's build, whose artefacts it reuses.
set -euo pipefail
cd "$(dirname "$0")/.."

cycles="${1:-10000}"

if ! command -v valgrind >/dev/null 2>&1; then
    apt-get update
    apt-get install -y valgrind
fi

exe=$(cargo test --workspace --profile fast-release --test hardening_memory --no-run --message-format=json 2>/dev/null \
    | grep '"name":"hardening_memory"' \
    | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
if [ -z "$exe" ] || [ ! -x "$exe" ]; then
    echo "memcheck: could not build tests/hardening_memory.rs" >&2
    cargo test --workspace --profile fast-release --test hardening_memory --no-run
    exit 1
fi

log=$(mktemp)
trap 'rm -f "$log"' EXIT
echo "memcheck: $cycles cycles of $exe"
start=$(date +%s)
status=0
SMA_MEMCHECK_CYCLES="$cycles" valgrind \
    --tool=memcheck \
    --leak-check=full \
    --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect \
    --error-exitcode=1 \
    --track-origins=yes \
    --suppressions=scripts/memcheck.supp \
    --log-file="$log" \
    "$exe" --ignored --exact memcheck_cycles --test-threads=1 || status=$?
end=$(date +%s)

summary=$(grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|in use at exit" "$log" | sed 's/^==[0-9]*== *//')
echo "$summary"
echo "memcheck: $cycles cycles in $((end - start)) s, valgrind exit $status"
if [ "$status" -ne 0 ]; then
    echo "--- valgrind log ---"
    cat "$log"
    exit "$status"
fi
