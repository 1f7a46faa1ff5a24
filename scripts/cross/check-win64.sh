#!/usr/bin/env bash
# Checks the win64 FMU binary (PE32+ DLL):
#   1. the export table names exactly the fmi2* functions of
#      scripts/cross/fmi2-exports.txt;
#   2. it imports only DLLs every Windows 10+ has: no MinGW runtime
#      (libgcc_s_seh-1.dll, libwinpthread-1.dll, libstdc++-6.dll) beside it.
#
# Usage: scripts/cross/check-win64.sh DLL
# Exit: 0 all pass, 1 a check failed, 2 usage error or missing tool.
# Needs x86_64-w64-mingw32-objdump (binutils-mingw-w64-x86-64, pulled in by
# gcc-mingw-w64-x86-64) or llvm-objdump.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
if [ $# -ne 1 ]; then
    echo "usage: $0 DLL" >&2
    exit 2
fi
dll=$1
[ -f "$dll" ] || { echo "check-win64: no such file: $dll" >&2; exit 2; }
objdump=$(command -v x86_64-w64-mingw32-objdump || command -v llvm-objdump || true)
[ -n "$objdump" ] || { echo "check-win64: no PE objdump: apt-get install binutils-mingw-w64-x86-64" >&2; exit 2; }

# System DLLs of Windows 10+ (api-ms-win-core-* are its API sets). Rust's std
# imports these; bcryptprimitives.dll (ProcessPrng) is Windows 10+ only.
system='^(kernel32|ntdll|msvcrt|advapi32|bcrypt|bcryptprimitives|userenv|ws2_32|shell32|ole32|api-ms-win-core-[a-z0-9-]+)\.dll$'

failures=0
pass() { echo "ok:   $*"; }
fail() { failures=$((failures + 1)); echo "FAIL: $*"; }

dump=$("$objdump" -p "$dll")
echo "check-win64: $dll ($(printf '%s\n' "$dump" | awk '/^Magic/ {print "PE magic", $2; exit}'))"

# 1. Exports: the [Ordinal/Name Pointer] Table lists "[ i] name".
exported=$(printf '%s\n' "$dump" | sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' \
    | awk '/^\t\[/ {print $NF}' | sort -u)
expected=$(sort "$here/fmi2-exports.txt")
if [ "$exported" = "$expected" ]; then
    pass "export table: exactly the $(printf '%s\n' "$expected" | wc -l) fmi2* functions"
else
    fail "export table differs from fmi2-exports.txt (< missing, > extra):"
    diff <(printf '%s\n' "$expected") <(printf '%s\n' "$exported") | grep '^[<>]' | head -n 20 || true
fi

# 2. Imports.
imports=$(printf '%s\n' "$dump" | awk '/DLL Name:/ {print $3}' | sort -uf)
bad=$(printf '%s\n' "$imports" | grep -viE "$system" | grep . || true)
if [ -z "$bad" ]; then
    pass "imports only system DLLs: $(printf '%s\n' "$imports" | tr '\n' ' ')"
else
    fail "imports non-system DLLs: $(printf '%s\n' "$bad" | tr '\n' ' ')"
fi

if [ "$failures" -eq 0 ]; then
    echo "check-win64: all checks passed"
else
    echo "check-win64: $failures checks failed"
    exit 1
fi
