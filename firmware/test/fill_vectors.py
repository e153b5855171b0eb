#!/usr/bin/env python3
"""Fills in the CRCs of test/vectors.txt (run by hand after editing it; the file stays literal).

In a line field, `*????` becomes the CRC-16/CCITT-FALSE of the text before it, and
`*[TEXT]` becomes the CRC of TEXT (to write a line damaged after its CRC was computed).
"""
import re
import sys


def crc16(text: str) -> str:
    c = 0xFFFF
    for b in text.encode("ascii"):
        c ^= b << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) if c & 0x8000 else c << 1
            c &= 0xFFFF
    return "%04X" % c


def fill_field(f: str) -> str:
    m = re.search(r"\*\[(.*)\]$", f)
    if m:
        return f[: m.start()] + "*" + crc16(m.group(1))
    if f.endswith("*????"):
        return f[:-5] + "*" + crc16(f[:-5])
    return f


path = sys.argv[1] if len(sys.argv) > 1 else "test/vectors.txt"
out = []
for line in open(path, encoding="ascii").read().split("\n"):
    if line.startswith("#") or "\t" not in line:
        out.append(line)
        continue
    kind, *fields = line.split("\t")
    if kind in (">", "<", "encode", "parse", "reply", "bad"):
        fields[0 if kind != "bad" else 1] = fill_field(fields[0 if kind != "bad" else 1])
    out.append("\t".join([kind, *fields]))
open(path, "w", encoding="ascii").write("\n".join(out))
