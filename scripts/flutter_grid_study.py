#!/usr/bin/env python3
"""Grid convergence of a flutter point (docs/validation.md §5): the V_f and ω_f/ω_α of one Mach
number from the output directories of `stillgrid rom` (or `stillgrid boundary`) on a family of
grids, with the observed order, the Richardson-extrapolated value and the grid convergence index
(Roache) of the finest grid.

usage: flutter_grid_study.py DIR [DIR ...] [--mach 0.96] [--method reduced-order] [--json OUT]

Each DIR holds boundary.csv and, under M<mach>/, a run whose summary.json gives the cell count
(a pulse run or a V_f run). The grids need not be refined by a constant ratio: the spacing of
grid i is h_i = (N_finest / N_i)^(1/3), and the order p solves
    (f_1 - f_2) / (f_2 - f_3) = (h_1^p - h_2^p) / (h_2^p - h_3^p)
for the three finest grids (1 the coarsest of them). The extrapolation and GCI use the finest pair:
    f_ext = f_3 + (f_3 - f_2) / (r^p - 1),  GCI = F_s |f_3 - f_2| / |f_3| / (r^p - 1),
with r = h_2 / h_3. The scheme is second order, first at shocks: an observed p below about 1
(or above 4) says that the grids are not in the asymptotic range, and then the extrapolation is
not given, and the GCI is that of first order with the safety factor 3.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys


def observed_order(f, h):
    """Order p of f(h) = f* + C h^p through three (h, f), h decreasing; None if there is none."""
    d21, d32 = f[0] - f[1], f[1] - f[2]
    if d21 == 0 or d32 == 0 or (d21 > 0) != (d32 > 0):
        return None  # not monotone: no order
    target = d21 / d32

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - target

    lo, hi = 1e-3, 20.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def study(values, cells):
    """values: f per grid, cells: cell counts (any order). Returns a dict of the study."""
    order = sorted(range(len(cells)), key=lambda i: cells[i])
    f = [values[i] for i in order]
    n = [cells[i] for i in order]
    h = [(n[-1] / c) ** (1 / 3) for c in n]
    out = {"cells": n, "h": h, "values": f}
    if len(f) < 3:
        return out
    p = observed_order(f[-3:], h[-3:])
    r = h[-2] / h[-1]
    out["order"] = p
    asymptotic = p is not None and 0.95 <= p <= 4
    if asymptotic:
        out["extrapolated"] = f[-1] + (f[-1] - f[-2]) / (r ** p - 1)
        out["gci_finest"] = 1.25 * abs(f[-1] - f[-2]) / abs(f[-1]) / (r ** p - 1)
    else:
        out["gci_finest"] = 3.0 * abs(f[-1] - f[-2]) / abs(f[-1]) / (r - 1)
    out["asymptotic"] = asymptotic
    return out


def read_point(directory, mach, method):
    with open(os.path.join(directory, "boundary.csv")) as fh:
        for row in csv.DictReader(fh):
            if abs(float(row["mach"]) - mach) < 5e-4 and row["method"] == method and row["vf"]:
                return float(row["vf"]), float(row["freq_ratio"])
    sys.exit(f"{directory}/boundary.csv: no {method} point at M = {mach}")


def read_cells(directory, mach):
    for path in sorted(glob.glob(os.path.join(directory, f"M{mach:.3f}", "*", "summary.json"))):
        with open(path) as fh:
            s = json.load(fh)
        if "cells" in s:
            return int(s["cells"])
    sys.exit(f"{directory}/M{mach:.3f}: no run with a summary.json giving the cell count")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--mach", type=float, default=0.96)
    ap.add_argument("--method", default="reduced-order")
    ap.add_argument("--json", help="write the study here")
    a = ap.parse_args()
    cells = [read_cells(d, a.mach) for d in a.dirs]
    points = [read_point(d, a.mach, a.method) for d in a.dirs]
    result = {"mach": a.mach, "method": a.method}
    for k, name in enumerate(("vf", "freq_ratio")):
        result[name] = study([p[k] for p in points], cells)
    print(f"M = {a.mach}, {a.method}")
    print("| cells | h | V_f | ω_f/ω_α |")
    print("|---:|---:|---:|---:|")
    vf, fr = result["vf"], result["freq_ratio"]
    for i, c in enumerate(vf["cells"]):
        print(f"| {c} | {vf['h'][i]:.3f} | {vf['values'][i]:.4f} | {fr['values'][i]:.4f} |")
    for name, s in (("V_f", vf), ("ω_f/ω_α", fr)):
        if "order" not in s:
            continue
        p = ("none (not monotone, or the differences do not shrink)" if s["order"] is None
             else f"{s['order']:.2f}")
        if s["asymptotic"]:
            print(f"{name}: observed order {p}, extrapolated {s['extrapolated']:.4f}, "
                  f"GCI of the finest grid {100 * s['gci_finest']:.1f} %")
        else:
            print(f"{name}: observed order {p}: not in the asymptotic range; first-order GCI "
                  f"(F_s = 3) of the finest grid {100 * s['gci_finest']:.1f} %")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(result, fh, indent=1)


if __name__ == "__main__":
    main()
