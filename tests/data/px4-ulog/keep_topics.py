#!/usr/bin/python3
"""Writes a ULog with only some topics' subscriptions and data (formats, info, parameters and
logged messages kept whole): keep_topics.py IN.ulg OUT.ulg topic1,topic2,..."""
import struct, sys
src, dst = sys.argv[1], sys.argv[2]
keep = set(sys.argv[3].split(',')) if len(sys.argv) > 3 else None
b = open(src, 'rb').read()
out = bytearray(b[:16])
pos = 16
subs = {}
kept_ids = set()
counts = {}
while pos + 3 <= len(b):
    size, typ = struct.unpack_from('<HB', b, pos)
    msg = b[pos:pos + 3 + size]
    t = chr(typ)
    body = b[pos + 3:pos + 3 + size]
    pos += 3 + size
    if t == 'A':
        multi, mid = struct.unpack_from('<BH', body, 0)
        name = body[3:].decode()
        subs[mid] = (name, multi)
        if keep is None or name in keep:
            kept_ids.add(mid); out += msg
        continue
    if t == 'D':
        mid, = struct.unpack_from('<H', body, 0)
        n = subs.get(mid, ('?', 0))
        counts[n] = counts.get(n, 0) + 1
        if mid in kept_ids: out += msg
        continue
    if t == 'R':
        mid, = struct.unpack_from('<H', body, 0)
        if mid in kept_ids: out += msg
        continue
    out += msg
open(dst, 'wb').write(out)
for k, v in sorted(counts.items()): print(k, v)
print(len(b), '->', len(out))
