#!/usr/bin/env python3
"""Plots of a steady run: convergence history and surface pressure (usage: plot_steady.py DIR)."""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(out):
    out = Path(out)
    summary = json.loads((out / "summary.json").read_text())
    hist = read_csv(out / "history.csv")
    cyc = [int(r["cycle"]) for r in hist]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].semilogy(cyc, [float(r["residual"]) for r in hist])
    ax[0].set_xlabel("cycle")
    ax[0].set_ylabel("density residual (RMS)")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[1].plot(cyc, [float(r["CL"]) for r in hist], label="CL")
    ax[1].plot(cyc, [10 * float(r["CD"]) for r in hist], label="10 CD")
    # Scale to the values after the start-up transient.
    late = [float(r[k]) * f for r in hist[len(hist) // 10:] for k, f in (("CL", 1), ("CD", 10))]
    if late:
        lo, hi = min(late), max(late)
        pad = 0.2 * (hi - lo) + 0.02
        ax[1].set_ylim(lo - pad, hi + pad)
    ax[1].set_xlabel("cycle")
    ax[1].legend()
    ax[1].grid(True, alpha=0.3)
    fig.suptitle(f"{summary['case']}: M={summary['mach']}, α={summary['alpha_deg']}°, "
                 f"{summary['cells']} cells, CL={summary['CL']:.4f}, CD={summary['CD']:.5f}")
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=120)

    surf = read_csv(out / "surface.csv")
    fig, ax = plt.subplots(figsize=(7, 5))
    upper = [(float(r["x"]), float(r["Cp"])) for r in surf if float(r["ny"]) >= 0]
    lower = [(float(r["x"]), float(r["Cp"])) for r in surf if float(r["ny"]) < 0]
    for pts, lab in ((upper, "upper"), (lower, "lower")):
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ".-", ms=3, label=lab)
    ax.invert_yaxis()
    ax.set_xlabel("x/c")
    ax.set_ylabel("Cp")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(f"{summary['case']}: surface pressure")
    fig.tight_layout()
    fig.savefig(out / "cp.png", dpi=120)
    print(f"plots: {out / 'convergence.png'}, {out / 'cp.png'}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_steady.py RESULTS_DIR")
    main(sys.argv[1])
