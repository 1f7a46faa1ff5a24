#!/usr/bin/env bash
# Are the cross toolchains here (scripts/cross/install-toolchains.sh installs
# them)? Exit 0 if every tool the cross builds and their tests need is found;
# else prints the missing ones and exits 1. Quiet with -q.
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
venv=${CROSS_VENV:-$root/.venv-cross}
missing=()
[ -x "$venv/bin/cargo-zigbuild" ] || missing+=("cargo-zigbuild ($venv)")
for tool in x86_64-w64-mingw32-gcc aarch64-linux-gnu-gcc qemu-aarch64-static llvm-strip; do
    command -v "$tool" >/dev/null || missing+=("$tool")
done
command -v wine64 >/dev/null || [ -x /usr/lib/wine/wine64 ] || missing+=(wine64)
targets=$(rustup target list --installed 2>/dev/null || true)
for t in x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin; do
    grep -qx "$t" <<<"$targets" || missing+=("rustup target $t")
done
if [ ${#missing[@]} -gt 0 ]; then
    [ "${1:-}" = -q ] || echo "cross toolchains missing: ${missing[*]} (install: scripts/cross/install-toolchains.sh)"
    exit 1
fi
