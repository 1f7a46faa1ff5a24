#!/usr/bin/env bash
# Runs the paper's 7 V two-cycle protocol through tests/c/paper_protocol.c (a
# small C importer of our own) against each built FMU binary and compares the
# per-cycle figures digit by digit (and bit by bit: the C importer prints
# each double as %.17g and as its hex bits):
#   linux64        native gcc importer, dlopen of the glibc-2.17 .so
#   win64          MinGW importer under wine64, LoadLibrary of the DLL, with
#                  the test-only ProcessPrng shim beside it (Debian 12's wine 8
#                  lacks bcryptprimitives.dll; Windows 10+ has it)
#   aarch64-linux  aarch64-linux-gnu-gcc importer under qemu-aarch64-static
# Each run first unloads and reloads the binary with an idle instance left
# alive (an importer such as fmi4c does): the run's instance must get another
# handle and the idle one must still answer, at ambient (paper_protocol.c;
# the handles go to stderr). The Mac binary cannot be run here.
#
# Usage: scripts/cross/run-paper-platforms.sh [BINARIES_DIR]
#   BINARIES_DIR: the binaries/ folder build-fmu-binaries.sh wrote (default:
#   $CARGO_TARGET_DIR/fmu-binaries/binaries); platforms missing there are
#   skipped with a message. FMU_GUID overrides the GUID read from the
#   modelDescription.xml the build generated.
# Writes WORK=$CARGO_TARGET_DIR/paper-platforms/<platform>.txt; exits 0 if
# every platform run gives bit-identical figures, 1 if not or a run fails.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target_dir=${CARGO_TARGET_DIR:-$root/target}
bin=${1:-$target_dir/fmu-binaries/binaries}
work=$target_dir/paper-platforms
src=$root/tests/c/paper_protocol.c
shim=$root/tests/c/processprng_shim.c
model=SmaBipennateActuator
mkdir -p "$work"

say() { echo "run-paper-platforms: $*"; }

guid=${FMU_GUID:-}
if [ -z "$guid" ]; then
    xml=$(ls -t "$target_dir"/*/release/build/sma-actuator-*/out/modelDescription.xml 2>/dev/null | head -n 1 || true)
    [ -n "$xml" ] || { say "no generated modelDescription.xml under $target_dir: build first or set FMU_GUID" >&2; exit 2; }
    guid=$(grep -o 'guid="[^"]*"' "$xml" | head -n 1 | cut -d'"' -f2)
fi
say "GUID $guid, binaries from $bin"

ran=()
run_linux64() {
    gcc -std=c99 -O2 -Wall -Wextra -pedantic -o "$work/paper_protocol" "$src" -ldl -lm
    "$work/paper_protocol" "$bin/linux64/$model.so" "$guid" >"$work/linux64.txt"
}

run_win64() {
    local wine dir=$work/win64
    wine=$(command -v wine64 || { [ -x /usr/lib/wine/wine64 ] && echo /usr/lib/wine/wine64; } || true)
    [ -n "$wine" ] || { say "win64: wine64 not found: run scripts/cross/install-toolchains.sh" >&2; return 1; }
    mkdir -p "$dir"
    # __USE_MINGW_ANSI_STDIO: MinGW's own printf, exact for %.17g.
    x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -pedantic -D__USE_MINGW_ANSI_STDIO=1 \
        -o "$dir/paper_protocol.exe" "$src"
    x86_64-w64-mingw32-gcc -shared -O2 -Wall -Wextra -o "$dir/bcryptprimitives.dll" "$shim" -ladvapi32
    cp "$bin/win64/$model.dll" "$dir/"
    # A prefix of our own; its first start takes ~20 s. Windows' stdout is
    # text mode (CRLF): the CRs go.
    (cd "$dir" && WINEPREFIX=$work/wineprefix WINEDEBUG=-all "$wine" paper_protocol.exe "$model.dll" "$guid") \
        | tr -d '\r' >"$work/win64.txt"
}

run_aarch64_linux() {
    aarch64-linux-gnu-gcc -std=c99 -O2 -Wall -Wextra -pedantic -o "$work/paper_protocol-aarch64" "$src" -ldl -lm
    qemu-aarch64-static -L /usr/aarch64-linux-gnu "$work/paper_protocol-aarch64" \
        "$bin/aarch64-linux/$model.so" "$guid" >"$work/aarch64-linux.txt"
}

for p in linux64 win64 aarch64-linux; do
    if ! ls "$bin/$p/$model".* >/dev/null 2>&1; then
        say "$p: no binary in $bin/$p: skipped"
        continue
    fi
    start=$(date +%s%N)
    "run_${p//-/_}" || { say "$p: the run failed"; exit 1; }
    say "$p: ran in $((($(date +%s%N) - start) / 1000000)) ms"
    ran+=("$p")
done
[ ${#ran[@]} -gt 0 ] || { say "no binary to run in $bin"; exit 1; }

# Side by side: figure name, then each platform's %.17g value.
header="figure"
files=()
for p in "${ran[@]}"; do
    header+="\t$p"
    files+=("$work/$p.txt")
done
printf "$header\n"
paste "${files[@]}" | awk -F'\t' '{
    split($1, a, " "); line = "cycle " a[2] " " a[3]
    for (i = 1; i <= NF; i++) { split($i, f, " "); line = line "\t" f[4] }
    print line }'

status=0
for p in "${ran[@]:1}"; do
    if cmp -s "$work/${ran[0]}.txt" "$work/$p.txt"; then
        say "$p: bit-identical to ${ran[0]}"
    else
        say "$p: DIFFERS from ${ran[0]}:"
        diff "$work/${ran[0]}.txt" "$work/$p.txt" || true
        status=1
    fi
done
exit $status
