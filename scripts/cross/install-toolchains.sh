#!/usr/bin/env bash
# Installs what the cross builds and their tests need on a Debian 12 machine
# (as root; idempotent, a second run only checks):
#   - Debian packages: the MinGW-w64 C toolchain (linker for win64, C
#     importer and test shim), wine64 (runs them), the aarch64 cross gcc (C
#     importer for aarch64) and qemu-user-static (runs it), llvm (llvm-strip
#     and llvm-lipo; the binaries are checked by `sma-actuator check-binary`);
#   - rustup targets: x86_64-pc-windows-gnu, aarch64-unknown-linux-gnu,
#     x86_64-apple-darwin + aarch64-apple-darwin (universal2);
#   - a venv (default .venv-cross at the repository root, or $CROSS_VENV)
#     with ziglang >= 0.16 and cargo-zigbuild from PyPI: zig links the glibc
#     2.17 and Mac binaries without a sysroot or SDK.
#
# Usage: scripts/cross/install-toolchains.sh
# Then: export PATH="$PWD/.venv-cross/bin:$PATH" (build-fmu-binaries.sh
# does it itself).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
venv=${CROSS_VENV:-$root/.venv-cross}
apt_packages=(gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64 gcc-aarch64-linux-gnu
    libc6-dev-arm64-cross qemu-user-static llvm python3-venv)
rust_targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin)

step() { echo "install-toolchains: $*"; }

missing=()
for p in "${apt_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    step "apt-get install ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
    step "Debian packages present"
fi

step "rustup targets: ${rust_targets[*]}"
rustup target add "${rust_targets[@]}"

if [ ! -x "$venv/bin/pip" ]; then
    step "venv $venv"
    python3 -m venv "$venv"
fi
step "ziglang >= 0.16 and cargo-zigbuild into $venv"
# ziglang >= 0.16: with older zig, cargo-zigbuild drops the exported-symbols
# list of the Mac dylib and every Rust symbol is exported.
"$venv/bin/pip" install -q "ziglang>=0.16" "cargo-zigbuild>=0.20"

step "versions: zig $("$venv/bin/python" -m ziglang version), $("$venv/bin/cargo-zigbuild" --version)," \
    "$(x86_64-w64-mingw32-gcc --version | head -n 1), $(aarch64-linux-gnu-gcc --version | head -n 1)"
