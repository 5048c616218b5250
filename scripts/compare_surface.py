#!/usr/bin/env python3
"""Where two steady solutions on the same wing grid differ: the wall pressure of two runs
(surface.csv of `stillgrid run`, the same grid, e.g. two dissipation settings), with the share of
Σ|ΔCp| over the wall faces and the mean |ΔCp| per band of the local chord and of the span, and the
faces that differ most (docs/validation.md §5, "The artificial dissipation").

usage: compare_surface.py RUN_A RUN_B [--patch wing] [--span 0.762] [--top 6]

The chord fraction of a face is its x between the smallest and largest x of the faces at its span
station (its z to 1e-4); the span fraction is z / --span (the AGARD 445.6 semispan in m by
default). The faces are counted, not weighted by area.
"""
import argparse
import csv
import os
import sys


def load(run, patch, field="Cp"):
    """(x, z, ny, field) of the faces of `patch` in RUN/surface.csv."""
    path = os.path.join(run, "surface.csv")
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if r.get("patch") == patch]
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    if not rows:
        sys.exit(f"{path}: no faces of patch '{patch}'")
    if field not in rows[0]:
        sys.exit(f"{path}: no column '{field}' (written by an older stillgrid?)")
    return [(float(r["x"]), float(r["z"]), float(r["ny"]), float(r[field])) for r in rows]


def fractions(faces, span):
    """Per face (x, z, ...): its chord fraction, (x − x_min)/(x_max − x_min) of the faces at its
    span station (z to 1e-4), and its span fraction z / span."""
    stations = {}
    for x, z, *_ in faces:
        lo, hi = stations.get(round(z, 4), (x, x))
        stations[round(z, 4)] = (min(lo, x), max(hi, x))
    out = []
    for x, z, *_ in faces:
        lo, hi = stations[round(z, 4)]
        out.append(((x - lo) / max(hi - lo, 1e-12), z / span))
    return out, len(stations)


CHORD_BANDS = ((0, 0.05), (0.05, 0.3), (0.3, 0.7), (0.7, 0.95), (0.95, 1.01))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_a")
    ap.add_argument("run_b")
    ap.add_argument("--patch", default="wing")
    ap.add_argument("--span", type=float, default=0.762)
    ap.add_argument("--top", type=int, default=6)
    a = ap.parse_args()
    fa, fb = load(a.run_a, a.patch), load(a.run_b, a.patch)
    if len(fa) != len(fb) or any(abs(p[0] - q[0]) > 1e-6 or abs(p[1] - q[1]) > 1e-6
                                 for p, q in zip(fa, fb)):
        sys.exit(f"{a.run_a} and {a.run_b}: not the same wall faces (another grid?)")
    where, n_stations = fractions(fa, a.span)
    faces = [(c, sp, ny, cp, cq, cq - cp)
             for (c, sp), (_, _, ny, cp), (_, _, _, cq) in zip(where, fa, fb)]
    total = sum(abs(f[5]) for f in faces) or 1.0
    print(f"{len(faces)} faces, {n_stations} span stations; largest |dCp| "
          f"{max(abs(f[5]) for f in faces):.4f}")
    print("| band | faces | share of the sum of abs(dCp) | mean abs(dCp) |")
    print("|---|---:|---:|---:|")

    def band(name, test):
        sel = [f for f in faces if test(f)]
        if sel:
            s = sum(abs(f[5]) for f in sel)
            print(f"| {name} | {len(sel)} | {s / total:.2f} | {s / len(sel):.4f} |")

    for lo, hi in CHORD_BANDS:
        band(f"chord {lo:.2f}-{min(hi, 1):.2f}", lambda f, lo=lo, hi=hi: lo <= f[0] < hi)
    for lo, hi in ((0, 0.5), (0.5, 0.8), (0.8, 0.95), (0.95, 1.01)):
        band(f"span {lo:.2f}-{min(hi, 1):.2f}", lambda f, lo=lo, hi=hi: lo <= f[1] < hi)
    for f in sorted(faces, key=lambda f: -abs(f[5]))[: a.top]:
        side = "upper" if f[2] > 0 else "lower"
        print(f"x/c {f[0]:.3f}, span {f[1]:.3f}, {side}: Cp {f[3]:.4f} -> {f[4]:.4f}")


if __name__ == "__main__":
    main()
