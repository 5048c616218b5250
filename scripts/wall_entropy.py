#!/usr/bin/env python3
"""The entropy the scheme makes at the wall, per band of chord and per surface, for runs on any
grids (surface.csv of `stillgrid run`; its `entropy` column is (p/p∞)(ρ∞/ρ)^γ − 1 of the first
cell). In isentropic flow it is zero, so ahead of the shocks it measures the numerical error of
the solution, and a grid family shows whether that error falls with the cells
(docs/validation.md §5).

usage: wall_entropy.py RUN [RUN ...] [--patch wing] [--labels A,B,...]

Each row is a band of the local chord (compare_surface.py's bands) on the upper (ny > 0) or
lower surface; each column a run: the mean entropy error of the faces in the band (faces
counted, not weighted by area).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_surface as cs  # noqa: E402  (the loader and the chord bands)


def band_means(run, patch):
    faces = cs.load(run, patch, "entropy")
    where, _ = cs.fractions(faces, 1.0)
    out = {}
    for side in ("upper", "lower"):
        for lo, hi in cs.CHORD_BANDS:
            vals = [f[3] for f, (c, _) in zip(faces, where)
                    if lo <= c < hi and (f[2] > 0) == (side == "upper")]
            out[(side, lo, hi)] = sum(vals) / len(vals) if vals else None
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--patch", default="wing")
    ap.add_argument("--labels", help="comma-separated, one per run")
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else a.runs
    if len(labels) != len(a.runs):
        sys.exit(f"--labels: {len(labels)} labels for {len(a.runs)} runs")
    tables = [band_means(r, a.patch) for r in a.runs]
    print("| surface | chord | " + " | ".join(labels) + " |")
    print("|---|---|" + "---:|" * len(labels))
    for key in tables[0]:
        side, lo, hi = key
        cells = [f"{t[key]:+.2e}" if t[key] is not None else "–" for t in tables]
        print(f"| {side} | {lo:.2f}-{min(hi, 1):.2f} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
