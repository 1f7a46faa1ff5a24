#!/usr/bin/env bash
# The main job: build the FMU and the CLI, package the FMU, and run the
# paper's 7 V two-cycle protocol through the .fmu (loaded as an importer
# loads it), printing the per-cycle table beside the paper's figures: with
# Table 1's parameters, then with the preset that uses the paper's measured
# resistance. Each table has a column per form of the constitutive law:
# integrated (the default) and paper_rate (eq 2 as printed); the CSVs and
# plots are of the default. The preset runs natively too, and the two time
# series must be bit-identical (the same physics behind both).
#
# It builds the FMI 3.0 archive beside it from the same build (one
# SOURCE_DATE_EPOCH, so both descriptions carry the same date) and, with
# the venv of scripts/setup.sh, runs the protocol through both with fmpy:
# the same bits.
#
# Outputs: target/fmu/SmaBipennateActuator.fmu and
# target/fmu/SmaBipennateActuator-fmi3.fmu (every platform whose toolchain
# is installed), out/*.csv, out/*.png.
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
fmu=target/fmu/SmaBipennateActuator.fmu
fmu3=target/fmu/SmaBipennateActuator-fmi3.fmu
if [ -z "${SOURCE_DATE_EPOCH:-}" ] && epoch=$(git log -1 --format=%ct 2>/dev/null); then
    export SOURCE_DATE_EPOCH=$epoch
fi

# One build at the root gives both the CLI (tools/) and the cdylib (the
# FMU's binary): the workspace's default members.
cargo build --release
bin="$target/release/sma-actuator"

# Every platform when the cross toolchains are here: linux64 (glibc 2.17),
# win64, aarch64-linux, darwin (scripts/cross/build-fmu-binaries.sh).
if bash scripts/cross/have-toolchains.sh; then
    SMA_ACTUATOR_BIN="$bin" bash scripts/cross/build-fmu-binaries.sh
    "$bin" package --binaries "$target/fmu-binaries/binaries" --out "$fmu"
    "$bin" package --fmi-version 3 --binaries "$target/fmu-binaries/binaries-fmi3" --out "$fmu3"
else
    echo "only linux64 from this build; for all platforms: scripts/cross/install-toolchains.sh, then again"
    # The native .so needs this machine's glibc, not linux64's 2.17.
    host_glibc=$(getconf GNU_LIBC_VERSION | awk '{print $2}')
    "$bin" package --so "$target/release/libsma_actuator.so" --glibc-max "$host_glibc" --out "$fmu"
    "$bin" package --fmi-version 3 --so "$target/release/libsma_actuator_fmi3.so" \
        --glibc-max "$host_glibc" --out "$fmu3"
fi

echo
echo "== Table 1 parameters, through the FMU ($fmu) =="
"$bin" simulate --fmu "$fmu" --compare-laws --csv out/paper-table1-fmu.csv --plot out/paper-table1-fmu.png

echo
echo "== preset paper-measured-resistance (4.375 Ohm, no latent heat), through the FMU =="
"$bin" simulate --fmu "$fmu" --preset paper-measured-resistance --compare-laws \
    --csv out/paper-measured-resistance-fmu.csv --plot out/paper-measured-resistance-fmu.png

echo
echo "== the same preset natively (no FMU) =="
"$bin" simulate --preset paper-measured-resistance \
    --csv out/paper-measured-resistance.csv --plot out/paper-measured-resistance.png
cmp out/paper-measured-resistance.csv out/paper-measured-resistance-fmu.csv
echo "native and FMU time series of the preset: bit-identical"

echo
echo "== the FMI 3.0 archive ($fmu3) beside the FMI 2.0 one, through fmpy =="
if [ -x .venv/bin/python ]; then
    .venv/bin/python scripts/fmi3-beside.py "$fmu" "$fmu3" docs/paper-7v-input.csv
else
    echo "no .venv: scripts/setup.sh makes it; then this runs both archives through fmpy"
fi
