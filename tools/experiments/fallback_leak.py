#!/usr/bin/env python3
"""Energy injected by the vertex-plus-fallback contact (docs/contact.md, "Energy") in a run.

Reads the `FB t δ_f δ_v` lines that tools/experiments/fallback_leak.patch makes `sinew run`
print at each output row, and integrates W = ∫ −k δ_fⁿ dδ_v (trapezoid in δ_fⁿ).
Usage: fallback_leak.py FB_LINES K N
"""
import sys

path, k, n = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
rows = [l.split() for l in open(path) if l.startswith("FB ")]
t = [float(r[1]) for r in rows]
df = [float(r[2]) for r in rows]
dv = [float(r[3]) for r in rows]
w = pos = 0.0
for i in range(1, len(t)):
    dw = -k * 0.5 * (df[i] ** n + df[i - 1] ** n) * (dv[i] - dv[i - 1])
    w += dw
    pos += max(dw, 0.0)
fb = [i for i in range(len(t)) if df[i] > 0]
both = [i for i in fb if dv[i] > 0]
print(f"rows {len(t)}, with a fallback point {len(fb)}, of them with a vertex in contact {len(both)}")
if fb:
    print(f"fallback from t = {t[fb[0]]} to {t[fb[-1]]} s; largest fallback force {k * max(df) ** n:.4g} N")
print(f"injected work {w:.4e} J (positive part {pos:.4e} J)")
