#!/usr/bin/env python3
"""Writes a minimal macOS "SDK" for linking the FMU dylib with rust-lld.

    macos-sdk-stub.py ZIG_LIB_DIR OUT_DIR

OUT_DIR/usr/lib/libSystem.tbd is zig's text stub of libSystem
(ZIG_LIB_DIR/libc/darwin/libSystem.tbd: names only, no Apple code), with
its target lists rewritten for LLVM's TAPI reader: zig lists `arm64e`
(which it also links arm64 against) and `arm64e.x1`, which lld rejects;
here arm64e becomes arm64 and arm64e.x1 goes. libc.tbd and libm.tbd point at
it, as in Apple's SDK. libiconv.tbd is written here: the libc crate links
-liconv on Apple targets (zig ships no stub of it); it names the three
functions of /usr/lib/libiconv.2.dylib that crate declares. SDKROOT=OUT_DIR then lets `rust-lld -flavor darwin`
link with Rust's own exported-symbols list, which zig's Mach-O linker
ignores (the dylib would export every Rust symbol).
"""
import os
import re
import sys


def fix_targets(match):
    items = [t.strip() for t in match.group(1).replace("\n", " ").split(",") if t.strip()]
    out = []
    for t in items:
        if t.startswith("arm64e.x1-"):
            continue
        t = t.replace("arm64e-", "arm64-")
        if t not in out:
            out.append(t)
    return "targets: [ " + ", ".join(out) + " ]"


ICONV = """--- !tapi-tbd
tbd-version:     4
targets:         [ x86_64-macos, arm64-macos ]
install-name:    '/usr/lib/libiconv.2.dylib'
current-version: 7
compatibility-version: 7
exports:
  - targets:         [ x86_64-macos, arm64-macos ]
    symbols:         [ _iconv, _iconv_close, _iconv_open ]
...
"""


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: macos-sdk-stub.py ZIG_LIB_DIR OUT_DIR")
    source = os.path.join(sys.argv[1], "libc", "darwin", "libSystem.tbd")
    lib = os.path.join(sys.argv[2], "usr", "lib")
    with open(source, encoding="utf-8") as f:
        text = re.sub(r"targets:\s*\[([^\]]*)\]", fix_targets, f.read())
    os.makedirs(lib, exist_ok=True)
    with open(os.path.join(lib, "libSystem.tbd"), "w", encoding="utf-8") as f:
        f.write(text)
    with open(os.path.join(lib, "libiconv.tbd"), "w", encoding="utf-8") as f:
        f.write(ICONV)
    for alias in ("libc.tbd", "libm.tbd"):
        path = os.path.join(lib, alias)
        if os.path.lexists(path):
            os.remove(path)
        os.symlink("libSystem.tbd", path)


if __name__ == "__main__":
    main()
