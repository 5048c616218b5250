#!/usr/bin/env python3
"""Root locus of a reduced-order flutter model (`stillgrid rom`, one Mach number).

Usage:
    plot_root_locus.py MDIR [--output FILE] [--max-zeta 0.5]

Reads MDIR/root_locus.csv (vf, root, zeta, freq_ratio: every oscillatory eigenvalue of the
coupled model at each V_f) and MDIR/rom.json (the flutter point), and writes MDIR/root_locus.png
(or FILE): the damping zeta and the frequency ratio omega/omega_alpha of the roots against V_f,
the lightly damped ones only (zeta below --max-zeta: the aeroelastic branches, not the lag roots
of the aerodynamic fit), the flutter point marked. Exit status: 0 written, 1 bad input, 3
matplotlib missing.
"""
import argparse
import csv
import json
import sys
from pathlib import Path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mdir")
    ap.add_argument("--output")
    ap.add_argument("--max-zeta", type=float, default=0.5)
    a = ap.parse_args()
    d = Path(a.mdir)
    try:
        rows = list(csv.DictReader(open(d / "root_locus.csv", newline="")))
        rom = json.loads((d / "rom.json").read_text())
    except (OSError, ValueError) as e:
        print(f"plot_root_locus.py: {d}: {e}", file=sys.stderr)
        return 1
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_root_locus.py: matplotlib is missing", file=sys.stderr)
        return 3
    pts = [(float(r["vf"]), float(r["zeta"]), float(r["freq_ratio"])) for r in rows
           if float(r["zeta"]) < a.max_zeta]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    ax1.scatter([p[0] for p in pts], [p[1] for p in pts], s=4, c="tab:blue")
    ax2.scatter([p[0] for p in pts], [p[2] for p in pts], s=4, c="tab:blue")
    ax1.axhline(0, color="k", lw=0.8)
    if rom.get("vf") is not None:
        for ax, y in ((ax1, 0), (ax2, rom["freq_ratio"])):
            ax.plot([rom["vf"]], [y], "r*", ms=12, label=f"flutter V_f = {rom['vf']:.4f}")
        ax1.legend(fontsize=8)
    ax1.set_ylabel(r"damping $\zeta$")
    ax2.set_ylabel(r"$\omega/\omega_\alpha$")
    ax2.set_xlabel("speed index $V_f$")
    ax1.set_title(f"reduced-order model, M = {rom['mach']}: root locus")
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(a.output) if a.output else d / "root_locus.png"
    fig.savefig(out, dpi=120)
    print(f"plot_root_locus.py: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
