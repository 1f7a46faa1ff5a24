#!/usr/bin/env bash
# Cross-builds the FMU binaries, FMI 2.0 and FMI 3.0 (the two packages
# only, in one cargo run per target: `-p sma-actuator -p sma-actuator-fmi3
# --lib`, not the CLI or the importer), for each platform, strips them into
# the FMI layouts and checks each with `sma-actuator check-binary
# --fmi-version 2|3` (exports, glibc <= 2.17, NEEDED/imports, NODELETE, the
# Mac slices; tools/src/binary_check) and the Mac signatures with
# macho-signature.py:
#
#   OUT/binaries/linux64/SmaBipennateActuator.so        x86_64, glibc >= 2.17
#   OUT/binaries/win64/SmaBipennateActuator.dll         x86_64-pc-windows-gnu
#   OUT/binaries/aarch64-linux/SmaBipennateActuator.so  aarch64, glibc >= 2.17
#   OUT/binaries/darwin64/SmaBipennateActuator.dylib    universal x86_64+arm64
#   OUT/binaries/aarch64-darwin/SmaBipennateActuator.dylib  (the same file)
#
#   OUT/binaries-fmi3/x86_64-linux/SmaBipennateActuator.so     FMI 3.0, the same
#   OUT/binaries-fmi3/x86_64-windows/SmaBipennateActuator.dll  targets, under
#   OUT/binaries-fmi3/aarch64-linux/SmaBipennateActuator.so    the 3.0 platform
#   OUT/binaries-fmi3/x86_64-darwin/SmaBipennateActuator.dylib tuples
#   OUT/binaries-fmi3/aarch64-darwin/SmaBipennateActuator.dylib  (the same file)
#
# darwin64 is x86_64 in FMI 2.0.5 §2.3 and aarch64-darwin Apple Silicon;
# fmpy looks in darwin64 on both, so the universal dylib goes in both (and
# in both 3.0 tuples alike). `sma-actuator package --binaries OUT/binaries`
# packs the 2.0 archive, `--fmi-version 3 --binaries OUT/binaries-fmi3` the
# 3.0 one. The two cdylibs share every crate below them (sma-instance, the
# model, the solver), so the second costs its own thin layer and its link.
#
# Usage: scripts/cross/build-fmu-binaries.sh [PLATFORM...]
#   PLATFORM: linux64 win64 aarch64-linux darwin (default: all four)
# Environment: CARGO_TARGET_DIR (default: target), FMU_BINARIES_OUT (default:
#   $CARGO_TARGET_DIR/fmu-binaries), MANIFEST_PATH (default: the repository's
#   Cargo.toml), CROSS_VENV (default: .venv-cross, see install-toolchains.sh),
#   SMA_ACTUATOR_BIN (the checker: an `sma-actuator` CLI of this tree; default:
#   built here with the fast-release profile, a no-op after scripts/test.sh's
#   `cargo test`).
# Prints wall and CPU time per build and the sizes; exits 1 if a build or a
# check fails, 2 on a usage error or a missing tool.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
manifest=${MANIFEST_PATH:-$root/Cargo.toml}
target_dir=${CARGO_TARGET_DIR:-$(dirname "$manifest")/target}
out=${FMU_BINARIES_OUT:-$target_dir/fmu-binaries}
venv=${CROSS_VENV:-$root/.venv-cross}
model=SmaBipennateActuator
export CARGO_TARGET_DIR=$target_dir PATH="$venv/bin:$PATH"

platforms=("$@")
[ ${#platforms[@]} -gt 0 ] || platforms=(linux64 win64 aarch64-linux darwin)

need() {
    command -v "$1" >/dev/null || {
        echo "build-fmu-binaries: \`$1\` not found: run scripts/cross/install-toolchains.sh" >&2
        exit 2
    }
}
need cargo-zigbuild
need llvm-strip

# The checker, on this machine (not cross): the CLI of this tree.
checker=${SMA_ACTUATOR_BIN:-}
if [ -z "$checker" ]; then
    echo "build-fmu-binaries: the checker: cargo build -p sma-actuator-tools --bin sma-actuator --profile fast-release"
    nice cargo build -p sma-actuator-tools --bin sma-actuator --profile fast-release --manifest-path "$manifest"
    checker=$target_dir/fast-release/sma-actuator
fi
[ -x "$checker" ] || { echo "build-fmu-binaries: no checker at $checker" >&2; exit 2; }

# Every check of one binary for one platform (its folder or tuple) as the
# binary of FMI version 2 or 3; exits 1 if one fails.
check() {
    "$checker" check-binary "$1" --platform "$2" --fmi-version "$3"
}

# The two FMU packages, built together: one dependency graph, one cargo run.
packages=(-p sma-actuator -p sma-actuator-fmi3)

# Runs cargo on both packages with wall and CPU time printed after it.
timed() {
    local label=$1
    shift
    echo "build-fmu-binaries: $label: $* ${packages[*]}"
    /usr/bin/time -f "build-fmu-binaries: $label: wall %e s, CPU %U s user + %S s sys" \
        nice "$@" "${packages[@]}" --release --lib --manifest-path "$manifest"
}

# Strips a copy of the built binary into OUT/TREE/FOLDER/ and prints sizes.
install_stripped() {
    local built=$1 tree=$2 folder=$3 ext=$4 flags=$5 dest
    dest="$out/$tree/$folder/$model.$ext"
    mkdir -p "$(dirname "$dest")"
    # shellcheck disable=SC2086 # flags are words
    llvm-strip $flags -o "$dest" "$built"
    echo "build-fmu-binaries: $tree/$folder: $(stat -c %s "$built") bytes unstripped," \
        "$(stat -c %s "$dest") bytes stripped: $dest"
}

# Strips and checks both cdylibs of one target: the 2.0 one into
# binaries/FOLDER2, the 3.0 one into binaries-fmi3/TUPLE3. The file names
# are cargo's: lib<crate>.so, <crate>.dll.
install_both() {
    local release=$target_dir/$1/release folder2=$2 tuple3=$3 ext=$4 flags=$5 lib=lib
    [ "$ext" = dll ] && lib=
    install_stripped "$release/${lib}sma_actuator.$ext" binaries "$folder2" "$ext" "$flags"
    check "$out/binaries/$folder2/$model.$ext" "$folder2" 2
    install_stripped "$release/${lib}sma_actuator_fmi3.$ext" binaries-fmi3 "$tuple3" "$ext" "$flags"
    check "$out/binaries-fmi3/$tuple3/$model.$ext" "$tuple3" 3
}

build_linux64() {
    timed linux64 cargo zigbuild --target x86_64-unknown-linux-gnu.2.17
    install_both x86_64-unknown-linux-gnu linux64 x86_64-linux so --strip-all
}

# MinGW-w64's gcc links (Debian's gcc-mingw-w64-x86-64). +crt-static asks
# for libgcc and winpthread inside the DLL (no libgcc_s_seh-1.dll or
# libwinpthread-1.dll beside it). With Rust 1.95 the DLL imports the same
# without it (std already links those statically); the flag keeps it so if
# that changes, and the imports check (only system DLLs) would catch it either way.
build_win64() {
    need x86_64-w64-mingw32-gcc
    CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUSTFLAGS="-C target-feature=+crt-static" \
        timed win64 cargo build --target x86_64-pc-windows-gnu
    install_both x86_64-pc-windows-gnu win64 x86_64-windows dll --strip-all
}

build_aarch64_linux() {
    timed aarch64-linux cargo zigbuild --target aarch64-unknown-linux-gnu.2.17
    install_both aarch64-unknown-linux-gnu aarch64-linux aarch64-linux so --strip-all
}

# Mac: each architecture linked by rust-lld (ld64 flavour) against a stub
# libSystem made from zig's (macos-sdk-stub.py), not by cargo-zigbuild:
# zig's Mach-O linker ignores rustc's -exported_symbols_list and the dylib
# would export every Rust symbol (~2100). The linker also sets the install
# name and strips (-x: local symbols, -S: debug info), so the arm64 slice
# ships exactly as lld signed it (ad hoc; Apple Silicon loads no unsigned
# code) with no later tool rewriting it; check-binary checks that it is
# there and macho-signature.py its page hashes. llvm-lipo joins the two
# slices without touching them. The install name is the model identifier's,
# the same for the 2.0 and the 3.0 dylib.
build_darwin() {
    local sdk=$target_dir/macos-sdk-stub
    local lld zig_lib lipo triple var slices=() slices3=() link_args
    link_args="-C link-arg=-install_name -C link-arg=@rpath/$model.dylib -C link-arg=-x -C link-arg=-S"
    lld="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | awk '/^host:/ {print $2}')/bin/rust-lld"
    [ -x "$lld" ] || { echo "build-fmu-binaries: rust-lld not found at $lld" >&2; exit 2; }
    lipo=$(command -v llvm-lipo || command -v llvm-lipo-14 || true)
    [ -n "$lipo" ] || { echo "build-fmu-binaries: llvm-lipo not found: apt-get install llvm" >&2; exit 2; }
    zig_lib=$("$venv/bin/python" -c 'import ziglang, os; print(os.path.join(os.path.dirname(ziglang.__file__), "lib"))')
    python3 "$here/macos-sdk-stub.py" "$zig_lib" "$sdk"
    for triple in x86_64-apple-darwin aarch64-apple-darwin; do
        var=$(echo "$triple" | tr 'a-z-' 'A-Z_')
        env SDKROOT="$sdk" "CARGO_TARGET_${var}_LINKER=$lld" \
            "CARGO_TARGET_${var}_RUSTFLAGS=-C linker-flavor=ld64.lld $link_args" \
            /usr/bin/time -f "build-fmu-binaries: darwin $triple: wall %e s, CPU %U s user + %S s sys" \
            nice cargo build --target "$triple" "${packages[@]}" --release --lib --manifest-path "$manifest"
        slices+=("$target_dir/$triple/release/libsma_actuator.dylib")
        slices3+=("$target_dir/$triple/release/libsma_actuator_fmi3.dylib")
    done
    install_universal "$lipo" binaries darwin64 aarch64-darwin 2 "${slices[@]}"
    install_universal "$lipo" binaries-fmi3 x86_64-darwin aarch64-darwin 3 "${slices3[@]}"
}

# Joins the slices of one version into OUT/TREE/INTEL/ (a copy in
# OUT/TREE/ARM/), checks it as FMI version FMI (both slices) and the arm64
# slice's signature: page hashes recomputed (object cannot).
install_universal() {
    local lipo=$1 tree=$2 intel=$3 arm=$4 fmi=$5 dylib report
    shift 5
    dylib=$out/$tree/$intel/$model.dylib
    mkdir -p "$out/$tree/$intel" "$out/$tree/$arm"
    "$lipo" -create "$@" -output "$dylib"
    cp "$dylib" "$out/$tree/$arm/$model.dylib"
    echo "build-fmu-binaries: $tree/$intel: $(stat -c %s "$dylib") bytes (stripped by the linker): $dylib"
    # One universal file in both folders: both slices checked.
    check "$dylib" "$intel" "$fmi"
    cmp -s "$dylib" "$out/$tree/$arm/$model.dylib"
    if report=$(python3 "$here/macho-signature.py" "$dylib"); then
        echo "ok:   code signature (macho-signature.py): $(printf '%s\n' "$report" | paste -sd';' | sed 's/;/; /g')"
    else
        echo "FAIL: code signature (macho-signature.py): $(printf '%s\n' "$report" | paste -sd';' | sed 's/;/; /g')"
        exit 1
    fi
}

for p in "${platforms[@]}"; do
    case $p in
        linux64) build_linux64 ;;
        win64) build_win64 ;;
        aarch64-linux) build_aarch64_linux ;;
        darwin) build_darwin ;;
        *)
            echo "build-fmu-binaries: unknown platform \`$p\` (linux64, win64, aarch64-linux, darwin)" >&2
            exit 2
            ;;
    esac
done
echo "build-fmu-binaries: done: ${platforms[*]} in $out/binaries (FMI 2.0) and $out/binaries-fmi3 (FMI 3.0)"
