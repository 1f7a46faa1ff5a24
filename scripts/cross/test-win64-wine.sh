#!/usr/bin/env bash
# Runs the FMU package's Rust tests for x86_64-pc-windows-gnu under wine64:
# cargo cross-compiles the test executables (and the DLL they load) with
# MinGW-w64 and runs each through wine (CARGO_TARGET_..._RUNNER).
#
# Debian 12's wine 8 lacks bcryptprimitives.dll (Rust's std imports
# ProcessPrng from it; every Windows 10+ has it): the test-only shim
# tests/c/processprng_shim.c is built into a folder of its own that
# WINEPATH puts on the DLL search path. It goes nowhere near the .fmu.
#
# Usage: scripts/cross/test-win64-wine.sh [CARGO TEST ARGS...]
#   default: --tests (every integration and unit test of the package); e.g.
#   `--test fmi -- lifecycle::` for one suite (a module of tests/fmi/),
#   `-- --test-threads=1` to pass on.
# Environment: CARGO_TARGET_DIR, MANIFEST_PATH as in build-fmu-binaries.sh.
# Builds without LTO (tests, not the shipped DLL). Exit status: cargo's.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
manifest=${MANIFEST_PATH:-$root/Cargo.toml}
target_dir=${CARGO_TARGET_DIR:-$(dirname "$manifest")/target}
export CARGO_TARGET_DIR=$target_dir

wine=$(command -v wine64 || { [ -x /usr/lib/wine/wine64 ] && echo /usr/lib/wine/wine64; } || true)
for tool in "$wine" x86_64-w64-mingw32-gcc; do
    [ -n "$tool" ] && command -v "$tool" >/dev/null || {
        echo "test-win64-wine: wine64 or x86_64-w64-mingw32-gcc missing: run scripts/cross/install-toolchains.sh" >&2
        exit 2
    }
done

shim_dir=$target_dir/wine-shim
mkdir -p "$shim_dir"
x86_64-w64-mingw32-gcc -shared -O2 -Wall -Wextra -o "$shim_dir/bcryptprimitives.dll" \
    "$root/tests/c/processprng_shim.c" -ladvapi32

args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--tests)

# Same linker and static MinGW runtime as the shipped DLL; no LTO for tests.
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUSTFLAGS="-C target-feature=+crt-static"
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER=$wine
export CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16
# A prefix of our own (first start ~20 s); Z: maps / so the shim's folder
# is reachable as a Unix path.
export WINEPREFIX=$target_dir/wineprefix WINEDEBUG=-all WINEPATH=$shim_dir
# One wineserver for the whole run, kept until the end: under double load a
# run failed once as the server of one test executable exited while the next
# executable started.
wineserver=$(command -v wineserver || { [ -x /usr/lib/wine/wineserver64 ] && echo /usr/lib/wine/wineserver64; } || true)
if [ -n "$wineserver" ]; then
    mkdir -p "$WINEPREFIX"
    "$wineserver" -p
    trap '"$wineserver" -k 2>/dev/null || true' EXIT
fi
/usr/bin/time -f "test-win64-wine: wall %e s, CPU %U s user + %S s sys" \
    nice cargo test -p sma-actuator -p sma-actuator-fmi3 --release --target x86_64-pc-windows-gnu \
    --manifest-path "$manifest" "${args[@]}"
