#!/usr/bin/env python3
"""Extract the uncompressed vmlinux ELF from a compressed x86 kernel image (bzImage/vmlinuz).

Usage: extract-vmlinux.py VMLINUZ OUT

A bzImage is a small decompressor stub followed by the kernel proper, compressed with one of
gzip, xz, bzip2, lzma, zstd or lz4. We do not parse the boot header: we scan the file for the
magic bytes of each format, try to decompress from every hit, and keep the first result that is
a 64-bit x86-64 ELF file. The stub itself contains stray byte sequences that look like magic
numbers, hence "try every hit" rather than "take the first one".

Booting the ELF directly (QEMU's PVH entry) skips the in-guest decompression, which under TCG
emulation takes about half of the boot time.

Exit status: 0 and OUT written on success; 1 with a message on stderr otherwise.
"""

import bz2
import lzma
import os
import shutil
import subprocess
import sys
import zlib

# (name, magic bytes). zstd and lz4 have no decompressor in the standard library: for those the
# command-line tools are used when installed (and skipped with a notice when not).
MAGICS = [
    ("gzip", b"\x1f\x8b\x08"),
    ("xz", b"\xfd7zXZ\x00"),
    ("bzip2", b"BZh"),
    ("lzma", b"\x5d\x00\x00\x00"),
    ("zstd", b"\x28\xb5\x2f\xfd"),
    ("lz4", b"\x02\x21\x4c\x18"),
]

# The decompressed kernel is ~60 MB; a hit that inflates to far less is the stub's noise.
MIN_SIZE = 1 << 20


def is_x86_64_elf(data: bytes) -> bool:
    """ELF magic, ELFCLASS64, little endian, e_machine == EM_X86_64 (62)."""
    return (
        len(data) > 64
        and data[:4] == b"\x7fELF"
        and data[4] == 2
        and data[5] == 1
        and int.from_bytes(data[18:20], "little") == 62
    )


def decompress_with_tool(tool: list[str], blob: bytes) -> bytes:
    # The tools complain about the trailing bytes after the stream; what they wrote before
    # complaining is what we want, so their exit status is ignored and the ELF check decides.
    proc = subprocess.run(tool, input=blob, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    return proc.stdout


def try_decompress(name: str, blob: bytes) -> bytes:
    if name == "gzip":
        return zlib.decompressobj(16 + zlib.MAX_WBITS).decompress(blob)
    if name == "xz":
        return lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(blob)
    if name == "lzma":
        return lzma.LZMADecompressor(format=lzma.FORMAT_ALONE).decompress(blob)
    if name == "bzip2":
        return bz2.BZ2Decompressor().decompress(blob)
    if name == "zstd":
        return decompress_with_tool(["zstd", "-dcq"], blob)
    if name == "lz4":
        return decompress_with_tool(["lz4", "-dcq"], blob)
    raise ValueError(name)


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 1
    src, out = sys.argv[1], sys.argv[2]
    with open(src, "rb") as f:
        image = f.read()

    for name, magic in MAGICS:
        if name in ("zstd", "lz4") and shutil.which(name) is None:
            if magic in image:
                print(f"extract-vmlinux: {name} magic found but no '{name}' tool installed", file=sys.stderr)
            continue
        pos = image.find(magic)
        while pos != -1:
            try:
                data = try_decompress(name, image[pos:])
            except (OSError, EOFError, lzma.LZMAError, zlib.error, ValueError):
                data = b""
            if len(data) >= MIN_SIZE and is_x86_64_elf(data):
                tmp = out + ".tmp"
                with open(tmp, "wb") as f:
                    f.write(data)
                os.replace(tmp, out)
                print(
                    f"extract-vmlinux: {name} payload at offset {pos}: {len(data)} bytes of x86-64 ELF -> {out}",
                    file=sys.stderr,
                )
                return 0
            pos = image.find(magic, pos + 1)

    print(f"extract-vmlinux: no compressed x86-64 ELF payload found in {src}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
