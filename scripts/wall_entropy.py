#!/usr/bin/env python3
"""The entropy the scheme makes at the wall, per band of chord and per surface, for runs on any
grids (surface.csv of `stillgrid run`; its `entropy` column is (p/p∞)(ρ∞/ρ)^γ − 1 of the first
cell). In isentropic flow it is zero, so ahead of the shocks it measures the numerical error of
the solution, and a grid family shows whether that error falls with the cells
(docs/validation.md §5).

usage: wall_entropy.py RUN [RUN ...] [--patch wing] [--span 0.762] [--labels A,B,...]

Each row is a band of the local chord (compare_surface.py's bands) on the upper (ny > 0) or
lower surface, and optionally of the span (--span-band LO,HI as fractions); each column a run:
the mean entropy error of the faces in the band (faces counted, not weighted by area).
"""
import argparse
import importlib.util
import os
import sys

_spec = importlib.util.spec_from_file_location(
    "compare_surface", os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_surface.py"))
cs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cs)


def band_means(run, patch, span, span_band):
    faces = cs.load(run, patch, "entropy")
    where, _ = cs.fractions(faces, span)
    out = {}
    for side in ("upper", "lower"):
        for lo, hi in cs.CHORD_BANDS:
            vals = [f[3] for f, (c, s) in zip(faces, where)
                    if lo <= c < hi and span_band[0] <= s < span_band[1]
                    and (f[2] > 0) == (side == "upper")]
            out[(side, lo, hi)] = (sum(vals) / len(vals), len(vals)) if vals else None
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--patch", default="wing")
    ap.add_argument("--span", type=float, default=0.762)
    ap.add_argument("--span-band", default="0,1.01", help="LO,HI span fractions")
    ap.add_argument("--labels", help="comma-separated, one per run")
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else a.runs
    if len(labels) != len(a.runs):
        sys.exit(f"--labels: {len(labels)} labels for {len(a.runs)} runs")
    try:
        sb = tuple(float(v) for v in a.span_band.split(","))
        if len(sb) != 2 or not sb[0] < sb[1]:
            raise ValueError
    except ValueError:
        sys.exit(f"--span-band '{a.span_band}': expected LO,HI with LO < HI")
    tables = [band_means(r, a.patch, a.span, sb) for r in a.runs]
    print("| surface | chord | " + " | ".join(labels) + " |")
    print("|---|---|" + "---:|" * len(labels))
    for key in tables[0]:
        side, lo, hi = key
        cells = [f"{t[key][0]:+.2e}" if t[key] else "–" for t in tables]
        print(f"| {side} | {lo:.2f}-{min(hi, 1):.2f} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
