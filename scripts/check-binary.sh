#!/usr/bin/env bash
# Checks that an FMU binary (.so) is portable and exports only the FMI API:
#
#   1. its dynamic symbol table defines exactly the fmi2* functions of scripts/cross/fmi2-exports.txt, i.e.
#      FMI 2.0 (fmi2Functions.h; Co-Simulation and Model Exchange), global, and nothing else: no Rust-mangled
#      symbol (_ZN..., _R...) and no other global function or object;
#   2. it needs no GLIBC_x.y symbol version newer than GLIBC_BASELINE if
#      given, else than the glibc of the machine running this script: right
#      for the native test build (tests/fmi_exports.rs). The .so that ships
#      is the zigbuilt one, checked against 2.17 (scripts/cross/check-linux.sh,
#      or this script with GLIBC_BASELINE 2.17);
#   3. its NEEDED entries are only libc.so.6, libm.so.6, libgcc_s.so.1,
#      the dynamic loader ld-linux*, and libpthread, libdl, librt (kept
#      apart from libc before glibc 2.34, so needed by a 2.17 build);
#   4. its FLAGS_1 entry has NODELETE (build.rs links with -z nodelete): the
#      loader never unloads it, so an importer's dlclose and dlopen between
#      instances finds the live instances and FMU states as it left them.
#
# Usage: scripts/check-binary.sh PATH_TO_SO [GLIBC_BASELINE]
# Prints each check and its result; exits 0 if all pass, 1 if one fails,
# 2 on a usage error or a missing tool.
#
# Needs nm, objdump and readelf from binutils. They come with the Rust
# toolchain's usual setup (gcc/cc pulls binutils in), but a bare machine may
# lack them: .ci/run must `apt-get install -y binutils` if `nm` is missing.
#
# No linker version script is needed for check 1: rustc already links a
# cdylib with its own version script that exports only the #[no_mangle]
# extern functions (src/fmi2/ffi.rs) and makes every other symbol local.
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
    echo "usage: $0 PATH_TO_SO [GLIBC_BASELINE]" >&2
    exit 2
fi
so=$1
if [ ! -f "$so" ]; then
    echo "check-binary: no such file: $so" >&2
    exit 2
fi
for tool in nm objdump readelf; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "check-binary: \`$tool\` not found: install binutils (apt-get install -y binutils)" >&2
        exit 2
    fi
done

# The functions of fmi2Functions.h the FMU exports (the common ones, those of
# Co-Simulation and of Model Exchange): one list, shared with the cross-build
# checks and `sma-actuator package`.
expected_exports=$(grep . "$(dirname "$0")/cross/fmi2-exports.txt")
n_expected=$(printf '%s\n' "$expected_exports" | grep -c .)

allowed_needed='^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1|ld-linux[-a-z0-9_.]*\.so\.[0-9]+)$'

checks=0
failures=0
pass() {
    checks=$((checks + 1))
    echo "ok:   $*"
}
fail() {
    checks=$((checks + 1))
    failures=$((failures + 1))
    echo "FAIL: $*"
}
# Prints a list indented, at most 20 lines.
list() {
    local n
    n=$(printf '%s\n' "$1" | grep -c .)
    printf '%s\n' "$1" | head -n 20 | sed 's/^/        /'
    if [ "$n" -gt 20 ]; then
        echo "        ... and $((n - 20)) more"
    fi
}

echo "check-binary: $so"

# ------------------------------------------------------------ ELF type
type_line=$(readelf -h "$so" | awk -F: '/^ *Type:/ {gsub(/^ +/, "", $2); print $2}')
if [[ $type_line == DYN* ]]; then
    pass "ELF type: $type_line"
else
    fail "ELF type: \`$type_line\`, expected a shared object (DYN)"
fi

# ---------------------------------------------------------- 1. exports
# nm -D --defined-only -P: "name type value size"; the type letter is upper
# case for global symbols, lower case for local ones, W/V/w/v for weak. The
# absolute symbols (A) are the names of symbol versions a version script
# defines, not code or data: they are left out.
defined=$(nm -D --defined-only -P "$so" | awk '{print $1, $2}')
exported=$(printf '%s\n' "$defined" | awk '$2 ~ /^[B-Z]$/ {print $1}' | sed 's/@.*//' | sort -u)
exported_functions=$(printf '%s\n' "$defined" | awk '$2 == "T" {print $1}' | sed 's/@.*//' | sort -u)
n_exported=$(printf '%s\n' "$exported" | grep -c . || true)

missing=$(comm -23 <(printf '%s\n' "$expected_exports" | sort) <(printf '%s\n' "$exported_functions"))
extra=$(comm -13 <(printf '%s\n' "$expected_exports" | sort) <(printf '%s\n' "$exported"))
if [ -z "$missing" ]; then
    pass "exports all $n_expected fmi2* functions (defined, global, in .text)"
else
    fail "fmi2* functions not exported as defined global functions:"
    list "$missing"
fi
if [ -z "$extra" ]; then
    pass "exports nothing else: $n_exported global symbols in the dynamic symbol table, all fmi2*"
else
    fail "other global symbols are exported:"
    list "$extra"
fi

mangled=$(nm -D -P "$so" | awk '{print $1}' | grep -E '^(_ZN|_R[0-9A-Za-z_])' || true)
if [ -z "$mangled" ]; then
    pass "no Rust-mangled (_ZN..., _R...) dynamic symbol, defined or undefined"
else
    fail "Rust-mangled dynamic symbols:"
    list "$mangled"
fi

# ------------------------------------------------- 2. glibc versions
limit_name=${2:+the baseline glibc}
limit_name=${limit_name:-this machine\'s glibc}
host_glibc=${2:-$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}' || true)}
if [ -z "$host_glibc" ]; then
    host_glibc=$(ldd --version 2>/dev/null | head -n 1 | grep -oE '[0-9]+\.[0-9]+(\.[0-9]+)?$' || true)
fi
# Version references (.gnu.version_r), e.g. "0x0d696914 0x00 05 GLIBC_2.34".
needed_versions=$(objdump -p "$so" | grep -oE 'GLIBC_[0-9]+(\.[0-9]+)+' | sed 's/^GLIBC_//' | sort -uV)
newest=$(printf '%s\n' "$needed_versions" | tail -n 1)
if [ -z "$host_glibc" ]; then
    fail "cannot read this machine's glibc version (getconf GNU_LIBC_VERSION, ldd --version)"
elif [ -z "$newest" ]; then
    pass "needs no GLIBC symbol version ($limit_name: $host_glibc)"
else
    newest_symbols=$(objdump -T "$so" | grep -F "(GLIBC_$newest)" | awk '{print $NF}' | sort -u | tr '\n' ' ')
    echo "        GLIBC versions referenced: $(printf '%s\n' "$needed_versions" | tr '\n' ' ')"
    echo "        newest, GLIBC_$newest, for: $newest_symbols"
    top=$(printf '%s\n%s\n' "$newest" "$host_glibc" | sort -V | tail -n 1)
    if [ "$top" = "$host_glibc" ]; then
        pass "needs glibc >= $newest, not newer than $limit_name $host_glibc"
    else
        fail "needs GLIBC_$newest, newer than $limit_name $host_glibc"
    fi
fi
other_versions=$(objdump -p "$so" | awk '
    /required from/ { lib = $3; sub(/:$/, "", lib) }
    NF == 4 && $1 ~ /^0x/ && $4 !~ /^GLIBC_/ { v[lib] = v[lib] " " $4 }
    END { for (l in v) printf "%s:%s; ", l, v[l] }' | sed 's/; $//')
if [ -n "$other_versions" ]; then
    echo "        other symbol versions (informational): $other_versions"
fi

# ----------------------------------------------- 3. NEEDED libraries
needed=$(readelf -d "$so" | awk '/\(NEEDED\)/ {gsub(/[][]/, "", $NF); print $NF}')
bad_needed=$(printf '%s\n' "$needed" | grep -vE "$allowed_needed" | grep . || true)
if [ -z "$bad_needed" ]; then
    pass "NEEDED only among libc, libm, libgcc_s, ld-linux*, libpthread, libdl, librt: $(printf '%s\n' "$needed" | tr '\n' ' ')"
else
    fail "NEEDED entries outside libc, libm, libgcc_s, ld-linux:"
    list "$bad_needed"
fi
runpath=$(readelf -d "$so" | grep -E '\((RPATH|RUNPATH)\)' || true)
if [ -n "$runpath" ]; then
    echo "        note: the binary carries a search path: $runpath"
fi

# ------------------------------------------------------ 4. NODELETE
# readelf -d: "0x000000006ffffffb (FLAGS_1)            Flags: NOW NODELETE".
flags_1=$(readelf -d "$so" | awk '/\(FLAGS_1\)/ {sub(/.*Flags: */, ""); print}')
if [[ " $flags_1 " == *" NODELETE "* ]]; then
    pass "FLAGS_1: $flags_1 (dlclose never unloads it)"
else
    fail "FLAGS_1 lacks NODELETE (${flags_1:-no FLAGS_1 entry}): link with -z nodelete (build.rs)"
fi

echo
if [ "$failures" -eq 0 ]; then
    echo "check-binary: $checks checks passed"
else
    echo "check-binary: $failures of $checks checks failed"
    exit 1
fi
