#!/usr/bin/env python3
"""Checks the code signature of each slice of a (fat) Mach-O file.

    macho-signature.py FILE

For each slice prints its architecture and either "unsigned" or whether the
page hashes of its CodeDirectory match the bytes (what the kernel checks
before it runs arm64 code: Apple Silicon loads no unsigned or badly signed
code, ad hoc signatures included). Exit status: 1 if an arm64 slice is
unsigned or a signature does not match, else 0. No codesign tool exists
here; this recomputes the hashes the way it does.
"""
import hashlib
import struct
import sys

FAT_MAGIC = 0xCAFEBABE
MH_MAGIC_64 = 0xFEEDFACF
LC_CODE_SIGNATURE = 0x1D
CSMAGIC_CODEDIRECTORY = 0xFADE0C02
CPU_NAMES = {0x01000007: "x86_64", 0x0100000C: "arm64"}
HASHES = {1: hashlib.sha1, 2: hashlib.sha256}


def slices(data):
    """(cputype, offset, size) of each architecture."""
    if struct.unpack_from(">I", data, 0)[0] == FAT_MAGIC:
        n = struct.unpack_from(">I", data, 4)[0]
        return [struct.unpack_from(">iiII", data, 8 + 20 * i)[:1] + struct.unpack_from(">II", data, 16 + 20 * i)
                for i in range(n)]
    return [(struct.unpack_from("<i", data, 4)[0], 0, len(data))]


def signature(thin):
    """(dataoff, datasize) of LC_CODE_SIGNATURE, or None."""
    magic, _, _, _, ncmds, _, _, _ = struct.unpack_from("<IiiIIIII", thin, 0)
    if magic != MH_MAGIC_64:
        raise ValueError("not a 64-bit little-endian Mach-O")
    at = 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", thin, at)
        if cmd == LC_CODE_SIGNATURE:
            return struct.unpack_from("<II", thin, at + 8)
        at += size
    return None


def check_code_directory(thin, blob):
    """Number of pages whose hashes match; raises if one does not."""
    _, _, count = struct.unpack_from(">III", blob, 0)
    for i in range(count):
        kind, offset = struct.unpack_from(">II", blob, 12 + 8 * i)
        if struct.unpack_from(">I", blob, offset)[0] != CSMAGIC_CODEDIRECTORY or kind != 0:
            continue
        cd = blob[offset:]
        hash_offset, _, _, n_code, code_limit = struct.unpack_from(">IIIII", cd, 16)
        hash_size, hash_type, _, page_log2 = struct.unpack_from(">BBBB", cd, 36)
        page = 1 << page_log2
        for slot in range(n_code):
            chunk = thin[slot * page:min((slot + 1) * page, code_limit)]
            want = cd[hash_offset + slot * hash_size:hash_offset + (slot + 1) * hash_size]
            if HASHES[hash_type](chunk).digest()[:hash_size] != want:
                raise ValueError(f"page {slot} does not match its hash")
        return n_code
    raise ValueError("no CodeDirectory in the signature")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: macho-signature.py FILE")
    data = open(sys.argv[1], "rb").read()
    ok = True
    for cputype, offset, size in slices(data):
        arch = CPU_NAMES.get(cputype, hex(cputype))
        thin = data[offset:offset + size]
        sig = signature(thin)
        if sig is None:
            print(f"{arch}: unsigned")
            ok = ok and arch != "arm64"
            continue
        try:
            pages = check_code_directory(thin, thin[sig[0]:sig[0] + sig[1]])
            print(f"{arch}: signed, all {pages} page hashes match")
        except ValueError as e:
            print(f"{arch}: signature does not match: {e}")
            ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
