#!/usr/bin/env python3
"""Plot of a stillgrid flutter boundary (`stillgrid boundary CASE --output DIR`), like Fig. 8 of
the seed paper.

Usage:
    plot_boundary.py DIR [--output FILE]

Reads DIR/boundary.json (points [{mach, method, vf, freq_ratio, vf_uncertainty, vf_experiment,
freq_ratio_experiment, vf_linear, freq_ratio_linear, ...}], written by the boundary command;
a reduced-order boundary adds points with method "reduced-order") and writes DIR/boundary.png
(or FILE):

    top     flutter speed index V_f against Mach number: each method computed (error bars: the
            search's uncertainty), the experiment, the linear theory
    bottom  frequency ratio omega_f/omega_alpha against Mach number, the same curves

Points not found (no bracket, failed, pending) are left out. Exit status: 0 written, 1 bad
input, 3 matplotlib missing.
"""
import argparse
import json
import sys
from pathlib import Path

STYLE = {
    "transpiration": dict(color="tab:blue", marker="o", label="transpiration (grid never moves)"),
    "transpiration2": dict(color="tab:purple", marker="v", label="second-order transpiration"),
    "moving-grid": dict(color="tab:red", marker="s", label="moving grid"),
    "reduced-order": dict(color="tab:green", marker="^", label="reduced-order model"),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--output")
    a = ap.parse_args()
    src = Path(a.dir) / "boundary.json"
    try:
        points = json.loads(src.read_text())["points"]
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_boundary.py: {src}: {e}", file=sys.stderr)
        return 1
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_boundary.py: matplotlib is missing", file=sys.stderr)
        return 3
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 7.2), sharex=True)
    for key, ax, ylabel in (("vf", axes[0], "flutter speed index $V_f$"),
                            ("freq_ratio", axes[1], r"$\omega_f/\omega_\alpha$")):
        # Reference curves: one value per Mach number.
        ref = {}
        for p in points:
            ref.setdefault(p["mach"], p)
        machs = sorted(ref)
        for name, label, style in ((f"{key}_experiment", "experiment (Yates)", dict(
                color="k", marker="D", linestyle="-", mfc="none")),
                                   (f"{key}_linear", "linear theory (SDPM)", dict(
                                       color="0.5", marker="x", linestyle=":"))):
            xs = [m for m in machs if ref[m].get(name) is not None]
            ax.plot(xs, [ref[m][name] for m in xs], label=label, **style)
        methods = []
        for p in points:
            if p["method"] not in methods:
                methods.append(p["method"])
        for me in methods:
            got = sorted((p["mach"], p[key], p.get("vf_uncertainty")) for p in points
                         if p["method"] == me and p.get(key) is not None)
            if not got:
                continue
            st = dict(STYLE.get(me, dict(label=me)))
            xs = [g[0] for g in got]
            ys = [g[1] for g in got]
            err = [g[2] or 0 for g in got] if key == "vf" else None
            ax.errorbar(xs, ys, yerr=err, capsize=3, linestyle="-", **st)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("Mach number")
    axes[0].set_title("AGARD 445.6 weakened: flutter boundary")
    out = Path(a.output) if a.output else Path(a.dir) / "boundary.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_boundary.py: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
