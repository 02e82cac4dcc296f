#!/usr/bin/env python3
"""Writes strand_lock.hair: 400 wavy strands hanging from a ring (a lock of
explicit hair for the strands golden), with per-point thickness, by hand from
the cyHair layout. Deterministic; rerun only to change the test data."""
import math, random, struct, sys

rng = random.Random(3)
strands = []
for s in range(400):
    a, r = rng.uniform(0, 2 * math.pi), 0.12 * math.sqrt(rng.uniform(0, 1))
    x0, z0, ph = r * math.cos(a), r * math.sin(a), rng.uniform(0, 2 * math.pi)
    pts = []
    for k in range(30):
        t = k / 29
        pts.append((x0 * (1 + 0.6 * t) + 0.04 * math.sin(6 * t + ph), 0.6 - 1.1 * t,
                    z0 * (1 + 0.6 * t) + 0.04 * math.cos(6 * t + ph)))
    strands.append(pts)
pts = [q for p in strands for q in p]
head = b"HAIR" + struct.pack("<IIII", len(strands), len(pts), 1 | 2 | 4, 29)
head += struct.pack("<5f", 0.004, 0.0, 1.0, 1.0, 1.0) + b"vkhair test lock".ljust(88, b"\0")
body = b"".join(struct.pack("<H", len(p) - 1) for p in strands)
body += b"".join(struct.pack("<3f", *q) for q in pts)
body += b"".join(struct.pack("<f", 0.004 * (1 - 0.7 * (k / 29))) for p in strands for k in range(len(p)))
open(sys.argv[1] if len(sys.argv) > 1 else "strand_lock.hair", "wb").write(head + body)
