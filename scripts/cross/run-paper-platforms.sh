#!/usr/bin/env bash
# Runs the paper's 7 V two-cycle protocol through tests/c/paper_protocol.c (a
# small C importer of our own, FMI 2.0 or, built with -DFMI_VERSION=3, FMI
# 3.0) against each built FMU binary, both versions, and compares the
# per-cycle figures digit by digit (and bit by bit: the C importer prints
# each double as %.17g and as its hex bits):
#   FMI 2.0 folder  FMI 3.0 tuple
#   linux64         x86_64-linux    native gcc importer, dlopen of the glibc-2.17 .so
#   win64           x86_64-windows  MinGW importer under wine64, LoadLibrary of the
#                                   DLL, with the test-only ProcessPrng shim beside
#                                   it (Debian 12's wine 8 lacks
#                                   bcryptprimitives.dll; Windows 10+ has it)
#   aarch64-linux   aarch64-linux   aarch64-linux-gnu-gcc importer under
#                                   qemu-aarch64-static
# Every output, 2.0 and 3.0 on every platform, must be byte-identical to the
# first (the two FMUs share the instance, the model and the solver).
# Each run first unloads and reloads the binary with an idle instance left
# alive (an importer such as fmi4c does): the run's instance must get another
# handle and the idle one must still answer, at ambient (paper_protocol.c;
# the handles go to stderr). The Mac binaries cannot be run here.
#
# Usage: scripts/cross/run-paper-platforms.sh [BINARIES_DIR [BINARIES_FMI3_DIR]]
#   BINARIES_DIR: the binaries/ folder build-fmu-binaries.sh wrote (default:
#   $CARGO_TARGET_DIR/fmu-binaries/binaries), <platform>/SmaBipennateActuator.*.
#   BINARIES_FMI3_DIR: its binaries-fmi3/ folder (default:
#   $CARGO_TARGET_DIR/fmu-binaries/binaries-fmi3), <tuple>/SmaBipennateActuator.*.
#   Platforms missing there are skipped with a message, and so is the whole
#   3.0 folder if it is missing (a build of 2.0 only), except with CI set in
#   the environment: then a platform with a 2.0 binary and no 3.0 binary is
#   an error. FMU_GUID and FMU_TOKEN override the GUID and the
#   instantiationToken read from the newest modelDescription.xml the build
#   generated (the native build's or a cross build's).
# Writes WORK=$CARGO_TARGET_DIR/paper-platforms/<platform>.txt (2.0) and
# fmi3-<tuple>.txt (3.0); exits 0 if every run gives bit-identical figures,
# 1 if not, if a run fails or (CI) a 3.0 binary is missing, 2 without a GUID
# or token.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target_dir=${CARGO_TARGET_DIR:-$root/target}
bin2=${1:-$target_dir/fmu-binaries/binaries}
bin3=${2:-$target_dir/fmu-binaries/binaries-fmi3}
work=$target_dir/paper-platforms
src=$root/tests/c/paper_protocol.c
shim=$root/tests/c/processprng_shim.c
model=SmaBipennateActuator
mkdir -p "$work"

say() { echo "run-paper-platforms: $*"; }

# The value of ATTRIBUTE in the newest modelDescription.xml of the build
# script's out dirs named PATTERN (native: target/release, cross:
# target/<triple>/release); empty if there is none.
described() {
    local pattern=$1 attribute=$2 xml
    # shellcheck disable=SC2086 # the pattern is a glob
    xml=$(ls -t "$target_dir"/release/build/$pattern/out/modelDescription.xml \
        "$target_dir"/*/release/build/$pattern/out/modelDescription.xml 2>/dev/null | head -n 1 || true)
    [ -n "$xml" ] || return 0
    grep -o "$attribute=\"[^\"]*\"" "$xml" | head -n 1 | cut -d'"' -f2 || true
}

# The three platforms: runner, FMI 2.0 folder, FMI 3.0 tuple.
platforms=(
    "x86_64_linux linux64 x86_64-linux"
    "x86_64_windows win64 x86_64-windows"
    "aarch64_linux aarch64-linux aarch64-linux"
)

# What is there to run: "VERSION RUNNER FOLDER BINARY" lines, the 2.0 ones
# first (the first of all is the reference), then the 3.0 ones.
todo2=()
todo3=()
status=0
have3=1
if [ ! -d "$bin3" ]; then
    have3=0
    if [ -n "${CI:-}" ]; then
        say "no FMI 3.0 binaries folder $bin3 (CI is set: the 3.0 binaries are required)" >&2
        status=1
    else
        say "no FMI 3.0 binaries folder $bin3: the 3.0 runs skipped"
    fi
fi
for p in "${platforms[@]}"; do
    read -r runner folder2 tuple3 <<<"$p"
    b2=$(ls "$bin2/$folder2/$model".* 2>/dev/null | head -n 1 || true)
    if [ -n "$b2" ]; then
        todo2+=("2 $runner $folder2 $b2")
    else
        say "2.0 $folder2: no binary in $bin2/$folder2: skipped"
    fi
    [ "$have3" -eq 1 ] || continue
    b3=$(ls "$bin3/$tuple3/$model".* 2>/dev/null | head -n 1 || true)
    if [ -n "$b3" ]; then
        todo3+=("3 $runner $tuple3 $b3")
    elif [ -n "$b2" ] && [ -n "${CI:-}" ]; then
        say "3.0 $tuple3: no binary in $bin3/$tuple3, but a 2.0 one in $bin2/$folder2 (CI is set: required)" >&2
        status=1
    else
        say "3.0 $tuple3: no binary in $bin3/$tuple3: skipped"
    fi
done
todo=("${todo2[@]}" "${todo3[@]}")
[ ${#todo[@]} -gt 0 ] || { say "no binary to run in $bin2 or $bin3"; exit 1; }

guid=${FMU_GUID:-}
token=${FMU_TOKEN:-}
if [ ${#todo2[@]} -gt 0 ]; then
    # sma-actuator-<16 hex digits>: not sma-actuator-fmi3-<...>.
    [ -n "$guid" ] || guid=$(described 'sma-actuator-????????????????' guid)
    [ -n "$guid" ] || { say "no generated FMI 2.0 modelDescription.xml with a guid under $target_dir: build first or set FMU_GUID" >&2; exit 2; }
    say "FMI 2.0: GUID $guid, binaries from $bin2"
fi
if [ ${#todo3[@]} -gt 0 ]; then
    [ -n "$token" ] || token=$(described 'sma-actuator-fmi3-????????????????' instantiationToken)
    [ -n "$token" ] || { say "no generated FMI 3.0 modelDescription.xml with an instantiationToken under $target_dir: build first or set FMU_TOKEN" >&2; exit 2; }
    say "FMI 3.0: instantiationToken $token, binaries from $bin3"
fi

# Each runner: compile_<runner> VERSION compiles the importer for that FMI
# version and prints what run_<runner> takes first: run_<runner> IMPORTER
# BINARY TOKEN prints the figures. (Called after ||, so errexit is off in
# them: each failure returns by hand.)
compile_x86_64_linux() {
    local exe=$work/paper_protocol-fmi$1
    gcc -std=c99 -O2 -Wall -Wextra -pedantic -DFMI_VERSION="$1" -o "$exe" "$src" -ldl -lm || return 1
    echo "$exe"
}

compile_aarch64_linux() {
    local exe=$work/paper_protocol-fmi$1-aarch64
    aarch64-linux-gnu-gcc -std=c99 -O2 -Wall -Wextra -pedantic -DFMI_VERSION="$1" -o "$exe" "$src" -ldl -lm || return 1
    echo "$exe"
}

# The Windows binary, the importer and the shim go in one folder per version.
compile_x86_64_windows() {
    local dir=$work/win64-fmi$1
    mkdir -p "$dir" || return 1
    # __USE_MINGW_ANSI_STDIO: MinGW's own printf, exact for %.17g.
    x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -pedantic -D__USE_MINGW_ANSI_STDIO=1 \
        -DFMI_VERSION="$1" -o "$dir/paper_protocol.exe" "$src" || return 1
    x86_64-w64-mingw32-gcc -shared -O2 -Wall -Wextra -o "$dir/bcryptprimitives.dll" "$shim" -ladvapi32 || return 1
    echo "$dir"
}

run_x86_64_linux() { "$1" "$2" "$3"; }

run_aarch64_linux() { qemu-aarch64-static -L /usr/aarch64-linux-gnu "$1" "$2" "$3"; }

run_x86_64_windows() {
    local dir=$1 wine
    wine=$(command -v wine64 || { [ -x /usr/lib/wine/wine64 ] && echo /usr/lib/wine/wine64; } || true)
    [ -n "$wine" ] || { say "win64: wine64 not found: run scripts/cross/install-toolchains.sh" >&2; return 1; }
    cp "$2" "$dir/$model.dll" || return 1
    # A prefix of our own; its first start takes ~20 s. Windows' stdout is
    # text mode (CRLF): the CRs go.
    (cd "$dir" && WINEPREFIX=$work/wineprefix WINEDEBUG=-all "$wine" paper_protocol.exe "$model.dll" "$3") \
        | tr -d '\r'
}

labels=()
files=()
for item in "${todo[@]}"; do
    read -r version runner name binary <<<"$item"
    label="$version.0/$name"
    if [ "$version" = 2 ]; then
        out=$work/$name.txt key=$guid
    else
        out=$work/fmi3-$name.txt key=$token
    fi
    exe=$("compile_$runner" "$version") || { say "$label: the importer does not compile"; exit 1; }
    start=$(date +%s%N)
    "run_$runner" "$exe" "$binary" "$key" >"$out" || { say "$label: the run failed"; exit 1; }
    say "$label: ran in $((($(date +%s%N) - start) / 1000000)) ms ($binary)"
    labels+=("$label")
    files+=("$out")
done

# Side by side: figure name, then each run's %.17g value.
(IFS=$'\t' && echo "figure	${labels[*]}")
paste "${files[@]}" | awk -F'\t' '{
    split($1, a, " "); line = "cycle " a[2] " " a[3]
    for (i = 1; i <= NF; i++) { split($i, f, " "); line = line "\t" f[4] }
    print line }'

for i in "${!files[@]}"; do
    [ "$i" -gt 0 ] || continue
    if cmp -s "${files[0]}" "${files[$i]}"; then
        say "${labels[$i]}: bit-identical to ${labels[0]}"
    else
        say "${labels[$i]}: DIFFERS from ${labels[0]}:"
        diff "${files[0]}" "${files[$i]}" || true
        status=1
    fi
done
if [ "$status" -eq 0 ] && [ ${#files[@]} -eq 1 ]; then
    say "one run (${labels[0]}): nothing to compare it with"
elif [ "$status" -eq 0 ]; then
    say "all ${#files[@]} runs bit-identical: ${labels[*]}"
else
    say "FAILED (see above)"
fi
exit $status
