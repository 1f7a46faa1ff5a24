#!/usr/bin/env bash
# Checks the Mac FMU binary (universal Mach-O dylib, x86_64 + arm64):
#   1. it is a fat binary holding both architectures;
#   2. for each: the export trie (what dlsym sees) and the external defined
#      symbols are exactly the fmi2* functions of scripts/cross/fmi2-exports.txt
#      (older zig made cargo-zigbuild drop the exported-symbols list, and the
#      dylib exported every Rust symbol);
#   3. for each: it links only system dylibs (/usr/lib/..., /System/...);
#   4. the arm64 slice carries a code signature whose page hashes match
#      (macho-signature.py): Apple Silicon loads no unsigned code;
#   5. for each: thread-local variables (a non-empty __DATA,__thread_vars
#      section and MH_HAS_TLV_DESCRIPTORS in the header): dyld never unloads
#      such an image, so an importer's dlclose and dlopen between instances
#      finds the live instances as it left them (src/fmi2/pin.rs; the Linux
#      .so has -z nodelete for this, the DLL pins itself).
# It cannot be run here: built and checked, not run on a Mac.
#
# Usage: scripts/cross/check-darwin.sh DYLIB
# Exit: 0 all pass, 1 a check failed, 2 usage error or missing tool.
# Needs llvm-objdump and llvm-nm (Debian's llvm package) and python3.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
if [ $# -ne 1 ]; then
    echo "usage: $0 DYLIB" >&2
    exit 2
fi
dylib=$1
[ -f "$dylib" ] || { echo "check-darwin: no such file: $dylib" >&2; exit 2; }
for tool in llvm-objdump llvm-nm; do
    command -v "$tool" >/dev/null || { echo "check-darwin: \`$tool\` missing: apt-get install llvm" >&2; exit 2; }
done

failures=0
pass() { echo "ok:   $*"; }
fail() { failures=$((failures + 1)); echo "FAIL: $*"; }
expected=$(sort "$here/fmi2-exports.txt")
# Compares a symbol list (Mach-O names carry a leading underscore).
same_as_expected() {
    local what=$1 got
    got=$(sed 's/^_//' | sort -u)
    if [ "$got" = "$expected" ]; then
        pass "$what: exactly the $(printf '%s\n' "$expected" | wc -l) fmi2* functions"
    else
        fail "$what differs from fmi2-exports.txt (< missing, > extra; $(printf '%s\n' "$got" | grep -c .) symbols):"
        diff <(printf '%s\n' "$expected") <(printf '%s\n' "$got") | grep '^[<>]' | head -n 10 || true
    fi
}

echo "check-darwin: $dylib"
archs=$(llvm-objdump --macho --universal-headers "$dylib" | awk '/cputype CPU_TYPE_/ {sub("CPU_TYPE_", "", $2); print $2}' | sort | tr '\n' ' ')
if [ "$archs" = "ARM64 X86_64 " ]; then
    pass "universal binary: $archs"
else
    fail "expected a fat binary with ARM64 and X86_64, found: ${archs:-none}"
fi

for arch in x86_64 arm64; do
    # Process substitution, not a pipe: same_as_expected counts failures.
    same_as_expected "$arch export trie" \
        < <(llvm-objdump --macho --exports-trie --arch="$arch" "$dylib" | awk '/^0x/ {print $2}')
    same_as_expected "$arch external symbols" < <(llvm-nm --arch="$arch" -g --defined-only -j "$dylib")
    # --dylibs-used lists the dylib's own install name (LC_ID_DYLIB) too.
    id=$(llvm-objdump --macho --dylib-id --arch="$arch" "$dylib" | awk 'NR > 1 {print $1}')
    libs=$(llvm-objdump --macho --dylibs-used --arch="$arch" "$dylib" | awk 'NR > 1 {print $1}' | grep -vxF "$id" || true)
    bad=$(printf '%s\n' "$libs" | grep -vE '^(/usr/lib/|/System/Library/)' | grep . || true)
    if [ -z "$bad" ]; then
        pass "$arch links only system dylibs: $(printf '%s\n' "$libs" | tr '\n' ' ')(install name: $id)"
    else
        fail "$arch links non-system dylibs: $(printf '%s\n' "$bad" | tr '\n' ' ')"
    fi
    # Section headers: "Idx Name Size VMA Type", e.g. " 13 __thread_vars 000000a8 ... DATA";
    # a TLV descriptor is 3 pointers (24 bytes).
    tlv_size=$(llvm-objdump --macho --section-headers --arch="$arch" "$dylib" \
        | awk '$2 == "__thread_vars" {print $3; exit}')
    header=$(llvm-objdump --macho --private-header --arch="$arch" "$dylib")
    if [ -n "$tlv_size" ] && [ $((16#$tlv_size)) -gt 0 ] && grep -qw MH_HAS_TLV_DESCRIPTORS <<<"$header"; then
        pass "$arch has thread-local variables ($((16#$tlv_size / 24)) in __thread_vars, MH_HAS_TLV_DESCRIPTORS): dyld never unloads it"
    else
        fail "$arch has no thread-local variables (__thread_vars: ${tlv_size:-none}): dyld may unload it on dlclose"
    fi
done

if report=$(python3 "$here/macho-signature.py" "$dylib"); then
    pass "code signature: $(printf '%s\n' "$report" | tr '\n' ';' | sed 's/;$//; s/;/; /g')"
else
    fail "code signature: $(printf '%s\n' "$report" | tr '\n' ';' | sed 's/;$//; s/;/; /g')"
fi

if [ "$failures" -eq 0 ]; then
    echo "check-darwin: all checks passed (built and checked, not run on a Mac)"
else
    echo "check-darwin: $failures checks failed"
    exit 1
fi
