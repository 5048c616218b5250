#!/usr/bin/env python3
"""Grid convergence of a flutter point (docs/validation.md §5): the V_f and ω_f/ω_α of one Mach
number from the output directories of `stillgrid rom` (or `stillgrid boundary`) on a family of
grids, with the observed order, the Richardson-extrapolated value and the grid convergence index
(Roache) of the finest grid.

usage: flutter_grid_study.py DIR [DIR ...] [--mach 0.96] [--method reduced-order] [--json OUT]
       flutter_grid_study.py --family LABEL@MACH=DIR,DIR,... [--family ...] --plot OUT.png
                             [--line LABEL@MACH=VALUE ...] [--continuous LABEL|all]

Each DIR holds boundary.csv and, under M<mach>/, a run whose summary.json gives the cell count
(a pulse run or a V_f run). The grids need not be refined by a constant ratio: the spacing of
grid i is h_i = (N_finest / N_i)^(1/3), and the order p solves
    (f_1 - f_2) / (f_2 - f_3) = (h_1^p - h_2^p) / (h_2^p - h_3^p)
for the three finest grids (1 the coarsest of them). The extrapolation and GCI use the finest pair:
    f_ext = f_3 + (f_3 - f_2) / (r^p - 1),  GCI = F_s |f_3 - f_2| / |f_3| / (r^p - 1),
with r = h_2 / h_3. The scheme is second order, first at shocks: an observed p below about 1
(or above 4) says that the grids are not in the asymptotic range, and then the extrapolation is
not given, and the GCI is that of first order with the safety factor 3.

With --family (one per family of grids, each with its Mach number) the script prints the study of
each and, with --plot, draws V_f and ω_f/ω_α of every family against the cell size relative to the
coarsest grid of all, h = (N_min / N)^(1/3), with the experiment of each Mach number (from
boundary.csv) dashed, any --line value dotted, and the extrapolated value with its GCI band where a
family has an order. --continuous takes a family's values from the continuous-time crossing of its
reduced-order models (M<mach>/rom.json), free of the BDF2 structure's time-step error.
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


def read_point(directory, mach, method, continuous=False):
    """(V_f, ω_f/ω_α) of boundary.csv, or with `continuous` the continuous-time crossing of the
    reduced-order model (M<mach>/rom.json), which has no time-step error of the structure."""
    if continuous:
        path = os.path.join(directory, f"M{mach:.3f}", "rom.json")
        try:
            with open(path) as fh:
                r = json.load(fh)
        except OSError:
            sys.exit(f"{path}: cannot read it (--continuous needs the directories of `stillgrid rom`)")
        if r.get("vf_continuous") is None:
            sys.exit(f"{path}: the model has no continuous-time crossing (vf_continuous is null)")
        return float(r["vf_continuous"]), float(r["freq_ratio_continuous"])
    row = read_row(directory, mach, method)
    if not row or not row["vf"]:
        sys.exit(f"{directory}/boundary.csv: no {method} point at M = {mach}")
    return float(row["vf"]), float(row["freq_ratio"])


def read_row(directory, mach, method):
    """The row of boundary.csv for this Mach number and method, or None."""
    with open(os.path.join(directory, "boundary.csv")) as fh:
        for row in csv.DictReader(fh):
            if abs(float(row["mach"]) - mach) < 5e-4 and row["method"] == method:
                return row
    return None


def read_cells(directory, mach):
    for path in sorted(glob.glob(os.path.join(directory, f"M{mach:.3f}", "*", "summary.json"))):
        with open(path) as fh:
            s = json.load(fh)
        if "cells" in s:
            return int(s["cells"])
    sys.exit(f"{directory}/M{mach:.3f}: no run with a summary.json giving the cell count")


def family_study(dirs, mach, method, continuous=False):
    cells = [read_cells(d, mach) for d in dirs]
    points = [read_point(d, mach, method, continuous) for d in dirs]
    result = {"mach": mach, "method": method + (" (continuous time)" if continuous else "")}
    for k, name in enumerate(("vf", "freq_ratio")):
        result[name] = study([p[k] for p in points], cells)
    result["experiment"] = read_experiment(dirs[0], mach, method)
    return result


def read_experiment(directory, mach, method):
    """(V_f, ω_f/ω_α) of the experiment from boundary.csv, or None where it has none."""
    row = read_row(directory, mach, method)
    if row and row.get("vf_experiment"):
        return float(row["vf_experiment"]), float(row["freq_ratio_experiment"])
    return None


def report(result, label):
    print(f"{label}: {result['method']} at M = {result['mach']}")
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


def parse_labelled(text, option):
    """'LABEL@MACH=REST' -> (label, mach, rest)."""
    label, at, tail = text.rpartition("@")  # the label may hold '=', the Mach number not
    mach, sep, rest = tail.partition("=")
    try:
        if not sep or not at or not rest:
            raise ValueError
        return label, float(mach), rest
    except ValueError:
        sys.exit(f"{option} '{text}': expected LABEL@MACH=...")


def plot(families, lines, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("--plot needs matplotlib (python3-matplotlib)")
    n_min = min(min(r["vf"]["cells"]) for _, r in families)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    colours, seen = {}, set()
    for label, r in families:
        colour = colours.setdefault(r["mach"], f"C{len(colours)}")
        style = "s-." if r["mach"] in seen else "o-"  # a second family of one Mach number
        seen.add(r["mach"])
        for ax, key, k in ((axes[0], "vf", 0), (axes[1], "freq_ratio", 1)):
            s = r[key]
            h = [(n_min / c) ** (1 / 3) for c in s["cells"]]
            ax.plot(h, s["values"], style, color=colour, label=label, mfc="white")
            if s.get("asymptotic"):
                hx, f = 0.0, s["extrapolated"]
                band = s["gci_finest"] * abs(s["values"][-1])
                ax.errorbar([hx], [f], yerr=[band], fmt="*", color=colour, capsize=4, ms=10)
                ax.plot([hx, h[-1]], [f, s["values"][-1]], ":", color=colour, lw=1)
            if r["experiment"]:
                ax.axhline(r["experiment"][k], color=colour, ls="--", lw=0.8, alpha=0.7)
    for label, mach, value in lines:
        colour = colours.get(mach, "k")
        axes[0].axhline(value, color=colour, ls=":", lw=1.2)
        axes[0].annotate(label, (0.02, value), color=colour, fontsize=8,
                         xycoords=("axes fraction", "data"), va="bottom")
    for ax, name in ((axes[0], "flutter speed index V_f"), (axes[1], "ω_f / ω_α")):
        ax.set_xlabel(f"cell size h = ({n_min} / cells)^(1/3)")
        ax.set_ylabel(name)
        ax.set_xlim(left=-0.03)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("dashed: experiment (Yates); ★: extrapolated, GCI band", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="*")
    ap.add_argument("--mach", type=float, default=0.96)
    ap.add_argument("--method", default="reduced-order")
    ap.add_argument("--json", help="write the study here")
    ap.add_argument("--family", action="append", default=[],
                    help="LABEL@MACH=DIR,DIR,...: one family of grids (instead of DIRs)")
    ap.add_argument("--line", action="append", default=[],
                    help="LABEL@MACH=VALUE: a V_f to draw across the plot (another code, a paper)")
    ap.add_argument("--plot", help="draw the families here (PNG)")
    ap.add_argument("--continuous", action="append", default=[], metavar="LABEL",
                    help="take this family's continuous-time crossing (rom.json) instead of "
                         "boundary.csv's point; 'all' for every family")
    a = ap.parse_args()
    if a.dirs and a.family:
        sys.exit("give either DIRs or --family, not both")
    if a.dirs:
        families = [("", family_study(a.dirs, a.mach, a.method, bool(a.continuous)))]
    elif a.family:
        parsed = [parse_labelled(text, "--family") for text in a.family]
        unknown = set(a.continuous) - {label for label, _, _ in parsed} - {"all"}
        if unknown:
            sys.exit(f"--continuous {sorted(unknown)[0]!r}: no --family has that label")
        families = []
        for label, mach, rest in parsed:
            cont = label in a.continuous or "all" in a.continuous
            families.append((label, family_study(rest.split(","), mach, a.method, cont)))
    else:
        sys.exit("no grids: give DIRs or --family")
    for label, r in families:
        report(r, label or "family")
    if a.plot:
        lines = []
        for text in a.line:
            label, mach, rest = parse_labelled(text, "--line")
            try:
                lines.append((label, mach, float(rest)))
            except ValueError:
                sys.exit(f"--line '{text}': the value '{rest}' is not a number")
        plot([(label or f"M = {r['mach']}", r) for label, r in families], lines, a.plot)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(families[0][1] if a.dirs else {label: r for label, r in families}, fh,
                      indent=1)


if __name__ == "__main__":
    main()
