#!/usr/bin/env bash
# Checks a Linux FMU binary (x86_64 or aarch64 ELF) built for an old glibc
# baseline:
#   1. the dynamic symbol table exports exactly the fmi2* functions of
#      scripts/cross/fmi2-exports.txt and nothing else, none Rust-mangled;
#   2. no GLIBC_x.y symbol version newer than BASELINE (default 2.17,
#      manylinux2014) is referenced;
#   3. NEEDED only libc, libm, libgcc_s, the loader, and the pieces glibc
#      before 2.34 kept apart from libc (libpthread, libdl, librt);
#   4. FLAGS_1 has NODELETE (build.rs links with -z nodelete; zig's linker
#      takes it too): dlclose never unloads the library.
#
# Usage: scripts/cross/check-linux.sh SO [BASELINE]
# Exit: 0 all pass, 1 a check failed, 2 usage error or missing tool.
#
# Unlike scripts/check-binary.sh (this machine's glibc as the limit), the
# limit here is a fixed baseline, and readelf/nm of binutils read any ELF
# machine, so the same script checks the aarch64 binary.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: $0 SO [BASELINE]" >&2
    exit 2
fi
so=$1
baseline=${2:-2.17}
[ -f "$so" ] || { echo "check-linux: no such file: $so" >&2; exit 2; }
for tool in nm readelf; do
    command -v "$tool" >/dev/null || { echo "check-linux: \`$tool\` missing: apt-get install binutils" >&2; exit 2; }
done

failures=0
pass() { echo "ok:   $*"; }
fail() { failures=$((failures + 1)); echo "FAIL: $*"; }

echo "check-linux: $so ($(readelf -h "$so" | awk -F: '/Machine:/ {gsub(/^ +/, "", $2); print $2}'))"

# 1. Exports: global defined symbols of the dynamic table, minus the
#    absolute symbol-version names (type A).
exported=$(nm -D --defined-only -P "$so" | awk '$2 ~ /^[B-Z]$/ && $2 != "A" {print $1}' | sed 's/@.*//' | sort -u)
expected=$(sort "$here/fmi2-exports.txt")
if [ "$exported" = "$expected" ]; then
    pass "exports exactly the $(printf '%s\n' "$expected" | wc -l) fmi2* functions"
else
    fail "exports differ from fmi2-exports.txt (< missing, > extra):"
    diff <(printf '%s\n' "$expected") <(printf '%s\n' "$exported") | grep '^[<>]' | head -n 20 || true
fi
if nm -D -P "$so" | awk '{print $1}' | grep -qE '^(_ZN|_R[0-9A-Za-z_])'; then
    fail "Rust-mangled dynamic symbols present"
else
    pass "no Rust-mangled dynamic symbol"
fi

# 2. glibc baseline: every version referenced in .gnu.version_r.
versions=$(readelf -V "$so" | grep -oE 'GLIBC_[0-9]+(\.[0-9]+)+' | sed 's/^GLIBC_//' | sort -uV)
newest=$(printf '%s\n' "$versions" | tail -n 1)
echo "        GLIBC versions referenced: $(printf '%s\n' "$versions" | tr '\n' ' ')"
if [ -z "$newest" ]; then
    pass "references no GLIBC symbol version"
else
    symbols=$(readelf --dyn-syms -W "$so" | grep -F "@GLIBC_$newest" | awk '{print $8}' | sed 's/@.*//' | sort -u | tr '\n' ' ')
    top=$(printf '%s\n%s\n' "$newest" "$baseline" | sort -V | tail -n 1)
    if [ "$top" = "$baseline" ]; then
        pass "newest GLIBC symbol version $newest <= $baseline (for: $symbols)"
    else
        fail "needs GLIBC_$newest > baseline $baseline (for: $symbols)"
    fi
fi

# 3. NEEDED.
allowed='^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1|ld-linux[-a-z0-9_.]*\.so\.[0-9]+)$'
needed=$(readelf -d "$so" | awk '/\(NEEDED\)/ {gsub(/[][]/, "", $NF); print $NF}')
bad=$(printf '%s\n' "$needed" | grep -vE "$allowed" | grep . || true)
if [ -z "$bad" ]; then
    pass "NEEDED: $(printf '%s\n' "$needed" | tr '\n' ' ')"
else
    fail "NEEDED outside the system libraries: $(printf '%s\n' "$bad" | tr '\n' ' ')"
fi

# 4. NODELETE: "0x000000006ffffffb (FLAGS_1)  Flags: NOW NODELETE".
flags_1=$(readelf -d "$so" | awk '/\(FLAGS_1\)/ {sub(/.*Flags: */, ""); print}')
if [[ " $flags_1 " == *" NODELETE "* ]]; then
    pass "FLAGS_1: $flags_1 (dlclose never unloads it)"
else
    fail "FLAGS_1 lacks NODELETE (${flags_1:-no FLAGS_1 entry}): link with -z nodelete (build.rs)"
fi

if [ "$failures" -eq 0 ]; then
    echo "check-linux: all checks passed"
else
    echo "check-linux: $failures checks failed"
    exit 1
fi
