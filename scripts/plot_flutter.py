#!/usr/bin/env python3
"""Plot of a stillgrid flutter sweep (`stillgrid flutter CASE --vf ... --output DIR`).

Usage:
    plot_flutter.py DIR [--output FILE]

Reads DIR/summary.json (written by the sweep: flutter_vf, freq_ratio, runs[{vf, damping,
status, dir, ...}]) and, where they exist, DIR/<run dir>/history.csv (columns `time` and `xi1`).
Writes DIR/flutter.png (or FILE):

    left   damping zeta of the dominant response against V_f, the zero line, the interpolated
           flutter point; diverged runs are marked at the bottom edge (no damping), failed ones
           are left out
    right  (when histories exist) the generalised displacement xi1 against time for each run

Exit status: 0 written, 1 bad input (no summary), 3 matplotlib missing (the sweep warns and
goes on).
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path


def read_history(path):
    """(time, xi1) lists from a history.csv, or None when missing or without those columns."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError:
        return None
    if not rows or "time" not in rows[0] or "xi1" not in rows[0]:
        return None
    # Seconds where the run wrote them (aeroelastic runs: time_s); the flow's time unit depends on
    # the speed, so runs at different V_f compare only in seconds.
    key = "time_s" if "time_s" in rows[0] else "time"
    t, x = [], []
    for r in rows:
        try:
            tv, xv = float(r[key]), float(r["xi1"])
        except (TypeError, ValueError):
            continue
        if math.isfinite(tv) and math.isfinite(xv):
            t.append(tv)
            x.append(xv)
    return (t, x) if t else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("dir", help="the sweep directory (holds summary.json)")
    ap.add_argument("--output", help="the image (default DIR/flutter.png)")
    args = ap.parse_args()
    d = Path(args.dir)
    try:
        summary = json.loads((d / "summary.json").read_text())
    except (OSError, ValueError) as e:
        print(f"plot_flutter.py: {d / 'summary.json'}: {e}", file=sys.stderr)
        return 1
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_flutter.py: matplotlib is not installed; no plot", file=sys.stderr)
        return 3

    runs = sorted(summary.get("runs", []), key=lambda r: r["vf"])
    histories = []
    for r in runs:
        h = read_history(d / r.get("dir", "") / "history.csv") if r.get("dir") else None
        if h:
            histories.append((r, h))

    ncols = 2 if histories else 1
    fig, axes = plt.subplots(1, ncols, figsize=(6.0 * ncols, 4.5), squeeze=False)
    ax = axes[0][0]
    ok = [r for r in runs if r.get("damping") is not None]
    style = {"ok": ("o", "C0"), "not-converged": ("s", "C1")}
    if ok:
        ax.plot([r["vf"] for r in ok], [r["damping"] for r in ok], "-", color="0.6", lw=1)
    for status, (marker, color) in style.items():
        sel = [r for r in ok if r.get("status") == status]
        if sel:
            ax.plot([r["vf"] for r in sel], [r["damping"] for r in sel], marker, color=color,
                    label=status)
    ax.axhline(0.0, color="k", lw=0.8)
    diverged = [r for r in runs if r.get("status") == "diverged"]
    if diverged:
        lo = min([r["damping"] for r in ok] + [0.0])
        y = lo - 0.1 * (abs(lo) + 1e-3)
        ax.plot([r["vf"] for r in diverged], [y] * len(diverged), "v", color="C3",
                label="diverged (unstable)")
    fv = summary.get("flutter_vf")
    if fv is not None:
        fr = summary.get("freq_ratio")
        label = f"flutter V_f = {fv:.4f}" + (f", ω/ω_α = {fr:.3f}" if fr is not None else "")
        ax.plot([fv], [0.0], "*", color="C3", ms=14, label=label)
    elif summary.get("bracket"):
        a, b = summary["bracket"]
        ax.axvspan(a, b, color="C3", alpha=0.15, label=f"flutter between {a:g} and {b:g}")
    ax.set_xlabel("speed index $V_f$")
    ax.set_ylabel("damping ratio ζ (dominant response)")
    title = "flutter sweep"
    if summary.get("mach") is not None:
        title += f", M = {summary['mach']:g}"
    if summary.get("mass_ratio") is not None:
        title += f", μ = {summary['mass_ratio']:g}"
    ax.set_title(title)
    if summary.get("note"):
        ax.text(0.02, 0.02, summary["note"], transform=ax.transAxes, fontsize=7, va="bottom",
                wrap=True)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)

    if histories:
        ax2 = axes[0][1]
        for r, (t, x) in histories:
            ax2.plot(t, x, lw=1, label=f"V_f = {r['vf']:.4f} ({r.get('status', '?')})")
        ax2.set_xlabel("time (s; flow units where a run has no time_s)")
        ax2.set_ylabel("generalised displacement ξ₁")
        ax2.set_title("response")
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize=8)

    fig.tight_layout()
    out = Path(args.output) if args.output else d / "flutter.png"
    fig.savefig(out, dpi=120)
    print(f"plot_flutter.py: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
