#!/usr/bin/env bash
# The cost of one fmi2DoStep, printed (asserts nothing):
# 1. raw ctypes (tests/python/bench_steps.py): ours, an optional baseline
#    build (BASELINE_SO=path/to/libsma_actuator.so) and the trivial Dahlquist
#    FMU (benches/trivial_fmu, built here with rustc, never shipped), at
#    1 ms / 10 ms / 100 ms (paper protocol), a day of 60 s and a month of
#    900 s steps, and one doStep of 1e6 s and 1e7 s;
# 2. instructions per doStep inside fmi2DoStep (callgrind), if valgrind is there;
# 3. heap allocations per doStep of the .so (valgrind's dhat), if valgrind is there;
# 4. `cargo bench -p sma-actuator --bench physics` (the rlib path: wall time,
#    internal steps, allocations per step with a counting allocator, the
#    C boundary), unless NO_CARGO_BENCH=1;
# 5. fmpy's FMU2Slave and raw ctypes for 1 ms / 10 ms (tests/python/bench_dostep.py).
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
fmu=target/fmu/SmaBipennateActuator.fmu
so="$target/release/libsma_actuator.so"
trivial="$target/bench/libtrivial_fmu.so"

cargo build --release
mkdir -p "$target/bench"
rustc --edition 2021 -O --crate-type cdylib benches/trivial_fmu/trivial_fmu.rs -o "$trivial"
guid=$(grep -o 'guid="[^"]*"' "$(ls -t "$target"/release/build/sma-actuator-*/out/modelDescription.xml | head -1)" | cut -d'"' -f2)
sos=(--so "ours=$so")
if [ -n "${BASELINE_SO:-}" ]; then sos+=(--so "baseline=$BASELINE_SO"); fi
sos+=(--so "trivial=$trivial")

printf '\n== raw ctypes ==\n'
python3 tests/python/bench_steps.py --guid "$guid" "${sos[@]}"

if command -v valgrind >/dev/null; then
    printf '\n== instructions per fmi2DoStep (callgrind, inside fmi2DoStep) ==\n'
    for pair in "ours=$so" ${BASELINE_SO:+"baseline=$BASELINE_SO"} "trivial=$trivial"; do
        for case in 1ms 900s-month; do
            out=$(mktemp)
            valgrind --tool=callgrind --collect-atstart=no --toggle-collect=fmi2DoStep \
                --callgrind-out-file="$out" python3 tests/python/bench_steps.py \
                --guid "$guid" --so "$pair" --case "$case" 2>/dev/null | tail -1 >"$out.txt"
            steps=$(awk '{gsub(/[(),]/," "); print $4}' "$out.txt")
            ir=$(awk '/^summary:|^totals:/ {print $2; exit}' "$out")
            echo "${pair%%=*} $case: $ir instructions in $steps doSteps: $((ir / steps)) per doStep"
            rm -f "$out" "$out.txt"
        done
    done
    printf '\n== heap allocations per fmi2DoStep of the .so (dhat; the 1 ms paper protocol) ==\n'
    for pair in "ours=$so" ${BASELINE_SO:+"baseline=$BASELINE_SO"}; do
        out=$(mktemp)
        # Allocation counts of the whole process: python's own are subtracted
        # by running the trivial FMU the same way.
        for p in "$pair" "trivial=$trivial"; do
            valgrind --tool=dhat --dhat-out-file="$out" python3 tests/python/bench_steps.py \
                --guid "$guid" --so "$p" --case 1ms 2>&1 >/dev/null |
                grep -o 'Total: *[0-9,]* bytes in *[0-9,]* blocks' | tr -d , | awk '{print $5}'
        done | paste -sd' ' | awk -v l="${pair%%=*}" '{printf "%s: %.3f allocations per doStep (%d with it, %d with the trivial FMU, 50000 steps)\n", l, ($1-$2)/50000, $1, $2}'
        rm -f "$out"
    done
fi

if [ "${NO_CARGO_BENCH:-0}" != 1 ]; then
    printf '\n== cargo bench --bench physics (rlib) ==\n'
    cargo bench -p sma-actuator --bench physics
fi

printf '\n== fmpy FMU2Slave (tests/python/bench_dostep.py) ==\n'
"$target/release/sma-actuator" package --so "$so" --out "$fmu"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
SMA_ACTUATOR_FMU="$fmu" .venv/bin/python tests/python/bench_dostep.py "$@"
