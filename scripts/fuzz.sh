#!/usr/bin/env bash
# Call-sequence fuzzing of the FMU's C API (tests/hardening_sequences/):
# N seeded random sequences (default 100000) of up to 40 calls of all 44
# fmi2 functions, even ones on Co-Simulation instances, odd ones on Model
# Exchange instances, in release code (the fast-release profile: no LTO),
# on all cores; prints the figures (sequences and calls per interface, bad
# calls tried by kind, statuses by function) and every kind of failure
# found, then fails if there was any.
#
#   scripts/fuzz.sh [N] [SEED]
#   SMA_FUZZ_INTERFACE=cs|me scripts/fuzz.sh N    (one interface only)
#
# Replay one failing sequence: SMA_FUZZ_ONLY=k SMA_FUZZ_VERBOSE=1
#   cargo test --workspace --profile fast-release --test hardening_sequences random -- --nocapture
set -euo pipefail
cd "$(dirname "$0")/.."

n="${1:-100000}"
export SMA_FUZZ_CASES="$n"
export SMA_FUZZ_KEEP_GOING="${SMA_FUZZ_KEEP_GOING:-1}"
if [ -n "${2:-}" ]; then
    export SMA_FUZZ_SEED="$2"
fi
start=$(date +%s)
# --workspace: the features of scripts/test.sh's build, whose artefacts it reuses.
cargo test --workspace --profile fast-release --test hardening_sequences random_call_sequences -- --nocapture --test-threads=1
echo "fuzz: $n sequences in $(( $(date +%s) - start )) s (build included)"

# The FMI 3.0 functions: random sequences against the 3.0 state machine
# (fmi3/tests/fmi3/sequences.rs), as many.
start=$(date +%s)
SMA_FUZZ3_CASES="$n" SMA_FUZZ3_SEED="${2:-3}" cargo test --profile fast-release -p sma-actuator-fmi3 \
    --test fmi3 sequences -- --nocapture --test-threads=1
echo "fuzz: $n FMI 3.0 sequences in $(( $(date +%s) - start )) s (build included)"
