#!/usr/bin/env bash
# The cost of one fmi2DoStep, printed (asserts nothing):
# 1. raw ctypes (tests/python/bench_steps.py): ours, an optional baseline
#    build (BASELINE_SO=path/to/libsma_actuator.so) and the trivial Dahlquist
#    FMU (benches/trivial_fmu, built here with rustc, never shipped), at
#    1 ms / 10 ms / 100 ms (paper protocol), a day of 60 s and a month of
#    900 s steps (and the month at the tolerance 1e-6 a master may set), and
#    one doStep of 1e6 s and 1e7 s;
# 2. instructions per step (callgrind) and heap allocations per step (dhat),
#    if valgrind is there (through the ctypes loop; dhat: the blocks allocated
#    under the FMU binary's own frames, and the whole process's);
# 4. `cargo bench -p sma-actuator --bench physics` (the rlib path: wall time,
#    internal steps, allocations per step with a counting allocator, the
#    C boundary), unless NO_CARGO_BENCH=1;
# 5. fmpy's FMU2Slave and raw ctypes for 1 ms / 10 ms, and a year of 60 s
#    steps through FMU2Slave beside the trivial FMU (fmpy's own overhead)
#    (tests/python/bench_dostep.py).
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
    # The interpreter itself, not a shim (pyenv's is a script).
    py=$(python3 -c 'import sys; print(sys.executable)')
    steps() { # tool, out file, .so, case: the case under valgrind
        valgrind --tool="$1" --"$1"-out-file="$2" --num-callers=40 "$py" tests/python/bench_steps.py \
            --guid "$guid" --so "x=$3" --case "$4" >/dev/null 2>&1
    }
    per_step() { # count of a case, count of case none[, steps: 50000] -> per step, 2 decimals
        local n=${3:-50000}
        printf '%d.%02d' $((($1 - $2) / n)) $((($1 - $2) % n * 100 / n))
    }
    # dhat's JSON -> the blocks allocated with a frame of the FMU binary on
    # the stack (its code and the Rust std linked into it), and all blocks
    # ("tbk": total blocks; "tb" is bytes).
    blocks='import json, os, sys
d = json.load(open(sys.argv[1]))
lib = os.path.basename(sys.argv[2])
mine = lambda p: any(lib in d["ftbl"][f] or ": fmi2" in d["ftbl"][f] for f in p["fs"])
print(sum(p["tbk"] for p in d["pps"] if mine(p)), sum(p["tbk"] for p in d["pps"]))'
    out=$(mktemp)
    printf '\n== instructions per step (callgrind; a case minus case none, over its steps; Python loop and fmi2SetReal included) ==\n'
    for pair in "ours=$so" ${BASELINE_SO:+"baseline=$BASELINE_SO"} "trivial=$trivial"; do
        declare -A n=()
        for case in none 1ms 60s-day 900s-month 900s-tol1e-6; do
            steps callgrind "$out" "${pair#*=}" "$case"
            n[$case]=$(awk '/^totals:/ {print $2}' "$out")
        done
        ms=$(per_step "${n[1ms]}" "${n[none]}")
        month=$(per_step "${n[900s-month]}" "${n[none]}" 2880)
        loose=$(per_step "${n[900s-tol1e-6]}" "${n[none]}" 2880)
        echo "${pair%%=*}: 1 ms $ms, 60 s day $(per_step "${n[60s-day]}" "${n[none]}" 1440)," \
            "900 s month $month per step; 900 s / 1 ms = $(python3 -c "print(f'{$month / $ms:.2f}')")x;" \
            "at tolerance 1e-6 $loose, $(python3 -c "print(f'{$loose / $ms:.2f}')")x"
        unset n
    done
    printf '\n== heap allocations per step (dhat; case 1ms minus case none, over 50000 steps of one fmi2SetReal + one fmi2DoStep) ==\n'
    for pair in "ours=$so" ${BASELINE_SO:+"baseline=$BASELINE_SO"} "trivial=$trivial"; do
        own=() all=()
        for case in 1ms none; do
            steps dhat "$out" "${pair#*=}" "$case"
            read -r a b <<<"$(python3 -c "$blocks" "$out" "${pair#*=}")"
            own+=("$a") all+=("$b")
        done
        echo "${pair%%=*}: $(per_step "${own[@]}") per step in the FMU's code ($(per_step "${all[@]}") in the whole process, Python's included)"
    done
    rm -f "$out"
fi

if [ "${NO_CARGO_BENCH:-0}" != 1 ]; then
    printf '\n== cargo bench --bench physics (rlib) ==\n'
    cargo bench -p sma-actuator --bench physics
fi

printf '\n== fmpy FMU2Slave (tests/python/bench_dostep.py) ==\n'
# The native .so: checked against this machine's glibc, not linux64's 2.17.
"$target/release/sma-actuator" package --so "$so" --glibc-max "$(getconf GNU_LIBC_VERSION | awk '{print $2}')" --out "$fmu"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
SMA_ACTUATOR_FMU="$fmu" .venv/bin/python tests/python/bench_dostep.py --trivial "$trivial" "$@"
