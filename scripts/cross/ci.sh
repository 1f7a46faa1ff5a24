#!/usr/bin/env bash
# Every cross-platform step in order, with the wall time of each part, for
# CI (a fresh Debian 12 machine) or a developer:
#   1. install-toolchains.sh   Debian packages, rustup targets, zig venv
#   2. build-fmu-binaries.sh   linux64, win64, aarch64-linux, darwin: built,
#                              stripped, checked (exports, glibc, imports)
#   3. run-paper-platforms.sh  the paper protocol through the C importer on
#                              linux64, win64 (wine), aarch64 (qemu): same bits
#   4. test-win64-wine.sh      the package's Rust tests under wine
#
# Usage: scripts/cross/ci.sh [--skip-install] [--skip-wine-tests]
# Environment as the scripts it calls (CARGO_TARGET_DIR, MANIFEST_PATH, ...).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
install=1
wine_tests=1
for arg in "$@"; do
    case $arg in
        --skip-install) install=0 ;;
        --skip-wine-tests) wine_tests=0 ;;
        *) echo "usage: $0 [--skip-install] [--skip-wine-tests]" >&2; exit 2 ;;
    esac
done

times=()
part() {
    local name=$1 start
    shift
    start=$(date +%s)
    echo "=== cross: $name"
    "$@"
    times+=("$name: $(($(date +%s) - start)) s")
}

[ "$install" -eq 0 ] || part install bash "$here/install-toolchains.sh"
part build bash "$here/build-fmu-binaries.sh"
part paper-protocol bash "$here/run-paper-platforms.sh"
[ "$wine_tests" -eq 0 ] || part win64-rust-tests bash "$here/test-win64-wine.sh"

echo "=== cross: wall time per part"
printf '  %s\n' "${times[@]}"
