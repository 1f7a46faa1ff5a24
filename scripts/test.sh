#!/usr/bin/env bash
# The test command: formatting, lints, every Rust test, then the FMU built
# and packaged and checked through fmpy (pytest, in the venv .venv).
# Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
fmu=target/fmu/SmaBipennateActuator.fmu

# Each step prints its wall time when the next starts (and the last, with
# the total, at exit, also after a failure): what each part costs.
step_name=""
step_start=$SECONDS
step_done() {
    if [ -n "$step_name" ]; then
        printf '== %s: %d s ==\n' "$step_name" $((SECONDS - step_start))
    fi
}
step() {
    step_done
    step_name="$*"
    step_start=$SECONDS
    printf '\n== %s ==\n' "$*"
}
trap 'step_done; printf "== total: %d s ==\n" "$SECONDS"' EXIT

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings

# Release code without LTO (Cargo.toml's fast-release profile): the same
# results, a fraction of the build time. Only the shipped .so and CLI below
# are built with full LTO.
step "cargo test --workspace --profile fast-release"
cargo test --workspace --profile fast-release

step "hardening slices: seeded call-sequence fuzzing, valgrind memcheck"
bash scripts/fuzz.sh 10000
bash scripts/memcheck.sh 200

step "build, check and package the FMU"
cargo build --release
# Only the fmi2* symbols exported, no glibc newer than this machine's.
bash scripts/check-binary.sh "$target/release/libsma_actuator.so"
"$target/release/sma-actuator" package --so "$target/release/libsma_actuator.so" --out "$fmu"

step "python venv (.venv)"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

step "pytest tests/python"
SMA_ACTUATOR_BIN="$target/release/sma-actuator" SMA_ACTUATOR_FMU="$fmu" \
    .venv/bin/python -m pytest tests/python
