#!/usr/bin/env python3
"""Overlay the generalised displacement histories of two flutter sweeps (e.g. the two wall
methods), one panel per V_f present in both, and print the damping table of both.

Usage:
    compare_flutter.py SWEEP_A SWEEP_B [--labels A,B] [--out FILE.png] [--mode 1]

SWEEP_A, SWEEP_B: output directories of `stillgrid flutter` (summary.json, vf_*/history.csv).
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def history(path, mode):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    key = f"xi{mode}"
    return [float(r["time_s"]) for r in rows], [float(r[key]) for r in rows]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--labels", default="A,B")
    ap.add_argument("--out", default="flutter_compare.png")
    ap.add_argument("--mode", type=int, default=1)
    args = ap.parse_args(argv)
    labels = args.labels.split(",")
    sweeps = [json.loads((Path(d) / "summary.json").read_text()) for d in (args.a, args.b)]
    runs = [{round(r["vf"], 4): r for r in s["runs"]} for s in sweeps]
    common = sorted(set(runs[0]) & set(runs[1]))
    if not common:
        sys.exit("compare_flutter.py: the sweeps have no V_f in common")
    print(f"| V_f | ζ {labels[0]} | ζ {labels[1]} | f {labels[0]} (Hz) | f {labels[1]} (Hz) |")
    print("|---|---|---|---|---|")
    for v in common:
        ra, rb = runs[0][v], runs[1][v]
        fmt = lambda x, s: "—" if x is None else format(x, s)  # noqa: E731
        print(f"| {v:.2f} | {fmt(ra['damping'], '+.4f')} | {fmt(rb['damping'], '+.4f')} "
              f"| {fmt(ra['freq_hz'], '.2f')} | {fmt(rb['freq_hz'], '.2f')} |")
    for s, lab in zip(sweeps, labels):
        print(f"{lab}: flutter V_f = {s.get('flutter_vf')}, w_f/w_a = {s.get('freq_ratio')}")
    fig, axes = plt.subplots(1, len(common), figsize=(4.2 * len(common), 3.6), squeeze=False)
    for ax, v in zip(axes[0], common):
        for d, r, lab, style in ((args.a, runs[0][v], labels[0], "-"),
                                 (args.b, runs[1][v], labels[1], "--")):
            t, x = history(Path(d) / r["dir"] / "history.csv", args.mode)
            ax.plot(t, x, style, lw=1.2, label=lab)
        ax.set_title(f"V_f = {v:.2f}")
        ax.set_xlabel("t (s)")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel(f"generalised displacement ξ{args.mode}")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
