#!/usr/bin/env bash
# The test command: formatting, lints, every Rust test, then the FMU built
# and packaged and checked through fmpy (pytest, in the venv .venv).
# Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
fmu=target/fmu/SmaBipennateActuator.fmu
fmu3=target/fmu/SmaBipennateActuator-fmi3.fmu
# One generation date for both descriptions (and the same as a rebuild's):
# the commit's time, unless the caller pins another.
if [ -z "${SOURCE_DATE_EPOCH:-}" ] && epoch=$(git log -1 --format=%ct 2>/dev/null); then
    export SOURCE_DATE_EPOCH=$epoch
fi

# Each step's wall time, printed as it ends and all together at the end.
times=()
step_name="" step_start=$(date +%s)
step_end() {
    [ -z "$step_name" ] || times+=("$(($(date +%s) - step_start)) s  $step_name")
}
step() {
    step_end
    step_name="$*" step_start=$(date +%s)
    printf '\n== %s ==\n' "$*"
}
trap 'step_end; step_name=""; [ ${#times[@]} -eq 0 ] || { printf "\n== wall time per step ==\n"; printf "  %s\n" "${times[@]}"; printf "  %s s  total\n" "$SECONDS"; }' EXIT

# The cross part (scripts/cross/: win64, aarch64-linux, the Mac; the
# glibc-2.17 linux64 .so that ships) runs when the toolchains are here; CI
# (CI set) fails without them.
cross=1
if ! bash scripts/cross/have-toolchains.sh; then
    [ -z "${CI:-}" ] || { echo "CI is set: the cross toolchains are required" >&2; exit 1; }
    cross=0
fi

# The venv is set-up, not a test: scripts/setup.sh makes it and stamps it
# with the requirements it installed. Checked first, so a missing one does
# not wait for the builds.
if [ ! -x .venv/bin/python ] || [ "$(cat .venv/requirements.stamp 2>/dev/null)" != "$(bash scripts/venv-stamp.sh)" ]; then
    echo ".venv is missing or set up from other requirements: run scripts/setup.sh, then again" >&2
    exit 1
fi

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

step "build, check and package the FMUs (FMI 2.0 and 3.0)"
cargo build --release
# Every check of the FMU binary (sma-actuator check-binary, the checks of
# tools/src/binary_check): only the fmi2* symbols exported, NEEDED, NODELETE,
# and no glibc newer than this machine's (the native build; the .so that
# ships is the cross-built one, checked against 2.17).
host_glibc=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}' || true)
[ -n "$host_glibc" ] || host_glibc=$(ldd --version | head -n 1 | grep -oE '[0-9]+\.[0-9]+$')
"$target/release/sma-actuator" check-binary "$target/release/libsma_actuator.so" --glibc-max "$host_glibc"
"$target/release/sma-actuator" check-binary "$target/release/libsma_actuator_fmi3.so" --fmi-version 3 \
    --glibc-max "$host_glibc"
if [ "$cross" -eq 1 ]; then
    # Built, stripped and checked (exports, glibc <= 2.17, imports, Mac
    # slices and signature) into $target/fmu-binaries/binaries/<platform>/.
    step "cross builds: linux64 (glibc 2.17), win64, aarch64-linux, darwin"
    SMA_ACTUATOR_BIN="$target/release/sma-actuator" bash scripts/cross/build-fmu-binaries.sh
    step "paper protocol, FMI 2.0 and 3.0, on linux64, win64 (wine), aarch64-linux (qemu): same bits"
    bash scripts/cross/run-paper-platforms.sh "$target/fmu-binaries/binaries" \
        "$target/fmu-binaries/binaries-fmi3"
    step "the FMI Rust tests on the shipped linux64 .so (zigbuilt, glibc 2.17)"
    # The suites (modules) of tests/fmi/ run here: bad_calls, derivatives,
    # guard_rails, lifecycle, me_calls, me_run, state, state_machine (the
    # skipped ones: the crate's Rust items, no .so, or not run here so far),
    # and tests/fmi_reload.rs.
    SMA_ACTUATOR_LIBRARY="$target/fmu-binaries/binaries/linux64/SmaBipennateActuator.so" \
        cargo test --workspace --profile fast-release --test fmi --test fmi_reload -- \
        --skip foreign_pointers:: --skip getters:: --skip golden_state:: --skip me_limits:: \
        --skip me_load:: --skip readme_variables:: --skip signatures:: --skip support_rng::
    step "the packages' Rust tests (FMI 2.0 and 3.0) for win64 under wine"
    bash scripts/cross/test-win64-wine.sh
    step "package every platform, both archives"
    "$target/release/sma-actuator" package --binaries "$target/fmu-binaries/binaries" --out "$fmu"
    "$target/release/sma-actuator" package --fmi-version 3 \
        --binaries "$target/fmu-binaries/binaries-fmi3" --out "$fmu3"
else
    "$target/release/sma-actuator" package --so "$target/release/libsma_actuator.so" \
        --glibc-max "$host_glibc" --out "$fmu"
    "$target/release/sma-actuator" package --fmi-version 3 \
        --so "$target/release/libsma_actuator_fmi3.so" --glibc-max "$host_glibc" --out "$fmu3"
fi


step "cross-check tree (target/cross-check)"
PATH="$PWD/.venv/bin:$PATH" bash scripts/cross/cross-check.sh "$fmu" target/cross-check "$target/release/sma-actuator"

# On the packaged .fmu: with the cross part, its linux64 binary is the
# zigbuilt glibc-2.17 .so that ships.
step "pytest tests/python"
SMA_ACTUATOR_BIN="$target/release/sma-actuator" SMA_ACTUATOR_FMU="$fmu" SMA_ACTUATOR_FMU3="$fmu3" \
    SMA_CROSS_CHECK_DIR=target/cross-check .venv/bin/python -m pytest tests/python

# A second, independent importer: fmi-sim (crates.io, the rust-fmi project)
# runs the .fmu in Co-Simulation and Model Exchange; .ci/run installs it into
# $target/tools. Skipped without it, except under CI.
step "second importer: fmi-sim, CS and ME, both archives (tests/python/fmi_sim_check.py)"
fmi_sim="${FMI_SIM:-$target/tools/bin/fmi-sim}"
if [ -x "$fmi_sim" ]; then
    SMA_FMI_SIM="$fmi_sim" SMA_ACTUATOR_BIN="$target/release/sma-actuator" SMA_ACTUATOR_FMU="$fmu" \
        SMA_ACTUATOR_FMU3="$fmu3" .venv/bin/python -m pytest tests/python/fmi_sim_check.py
elif [ -n "${CI:-}" ]; then
    echo "CI is set: fmi-sim is required at $fmi_sim (.ci/run installs it)" >&2
    exit 1
else
    echo "skipped: no fmi-sim at $fmi_sim (install: apt-get install libclang-dev;" \
        "cargo install fmi-sim --version 0.7.0 --locked --debug --root $target/tools)"
fi
