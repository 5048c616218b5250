#!/usr/bin/env python3
"""Compare two unsteady stillgrid runs, e.g. the moving-grid and transpiration wall methods
on the same grid and time step.

Usage:
    compare_methods.py DIR_A DIR_B [--labels A,B] [--out OUTDIR] [--shock-window X0,X1]

DIR_A and DIR_B are output directories of `stillgrid run CASE --output DIR` (unsteady).
Written into OUTDIR (default DIR_B):

    compare.png      CL-alpha and CM-alpha loops of the last period overlaid, and the
                     differences CL_B - CL_A, CM_B - CM_A over the last period
    compare_cp.png   mean Cp and first-harmonic Cp (re, im) of both runs overlaid
    compare.json     the numbers of the table below

A Markdown table is printed with, for each run and as B - A: CL and CM mean, first-harmonic
amplitude and phase relative to alpha (least-squares fit of a0 + a1 sin wt + b1 cos wt over
the last period, phase = atan2(b1, a1), positive = leads alpha), the upper-surface shock
position for the mean Cp and at max/min alpha (phi = 90/270 deg), cost per period, and the
max and RMS of CL_B(t) - CL_A(t) and CM_B(t) - CM_A(t) over the last period.  When the runs
have different time steps, the finer one is interpolated (periodic, linear in phase) onto
the phases of the coarser one.
Definitions (fits, shock position, chord frame) are those of plot_unsteady.py.
"""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_unsteady as pu  # noqa: E402


def wrap_deg(d):
    """Angle difference in (-180, 180]."""
    d = (d + 180.0) % 360.0 - 180.0
    return 180.0 if d == -180.0 else d


def last_period_on_common_phases(a, b, key):
    """key over the last period of A and of B at common phases, and whether one run was
    interpolated.  With different time steps the phases are those of the run with fewer
    steps per period; the other run is interpolated there (periodic, linear in phase), which
    is exact when its steps include those phases (steps per period an integer multiple)."""
    if a.N == b.N and math.isclose(a.dt, b.dt, rel_tol=1e-9):
        return a.last(key), b.last(key), False
    coarse, fine = (a, b) if a.N <= b.N else (b, a)
    pc = (coarse.omega * coarse.last("time")) % (2 * math.pi)
    pf = (fine.omega * fine.last("time")) % (2 * math.pi)
    o = np.argsort(pf)
    yf = np.interp(pc, pf[o], fine.last(key)[o], period=2 * math.pi)
    yc = coarse.last(key)
    return (yc, yf, True) if coarse is a else (yf, yc, True)


def run_numbers(run, window):
    """The per-run quantities of the comparison."""
    harm = pu.last_period_harmonics(run)
    upper, _, _ = pu.surface_sides(run)
    shocks = pu.shock_positions(run, upper, window) if upper is not None else None
    out = {"dir": str(run.dir), "case": run.name, "wall_method": run.method,
           "steps_per_period": run.N, "periods": run.periods_complete, "dt": run.dt,
           "alpha": {k: harm["alpha"][k] for k in ("mean", "amplitude", "phase_deg")},
           "shock_upper": shocks,
           "seconds_per_period": run.summary.get("seconds_per_period"),
           "mean_inner_cycles": float(np.mean(run.hist["inner_cycles"]))}
    for key in ("CL", "CM"):
        out[key] = {k: harm[key][k] for k in ("mean", "amplitude", "phase_deg", "half_peak_to_peak")}
    return out


def compare(a, b, window):
    """All numbers of the comparison as a JSON-ready dict (differences B - A)."""
    na, nb = run_numbers(a, window), run_numbers(b, window)
    diff = {}
    for key in ("CL", "CM"):
        diff[key] = {"mean": nb[key]["mean"] - na[key]["mean"],
                     "amplitude": nb[key]["amplitude"] - na[key]["amplitude"],
                     "phase_deg": wrap_deg(nb[key]["phase_deg"] - na[key]["phase_deg"])}
    shock = {}
    for k in ("mean", "max_alpha", "min_alpha"):
        sa = (na["shock_upper"] or {}).get(k)
        sb = (nb["shock_upper"] or {}).get(k)
        shock[k] = sb["x"] - sa["x"] if sa and sb else None
    diff["shock_upper_x"] = shock
    series = {}
    interpolated = False
    for key in ("CL", "CM"):
        ya, yb, interp = last_period_on_common_phases(a, b, key)
        interpolated |= interp
        d = yb - ya
        amp = na[key]["amplitude"]
        series[key] = {"max_abs": float(np.abs(d).max()), "rms": float(np.sqrt(np.mean(d ** 2))),
                       "max_abs_over_amplitude_A": float(np.abs(d).max() / amp) if amp > 0 else None}
    diff["time_series"] = series
    notes = []
    if interpolated:
        notes.append("different time steps: the finer run interpolated onto the phases of the "
                     "coarser one over the last period")
    ca, cb = a.summary.get("cells"), b.summary.get("cells")
    if ca != cb:
        notes.append(f"different grids: {ca} vs {cb} cells")
    for k in ("mach", "reduced_frequency"):
        if a.summary.get(k) != b.summary.get(k):
            notes.append(f"different {k}: {a.summary.get(k)} vs {b.summary.get(k)}")
    for r in (a, b):
        if r.periods_complete < 2:
            notes.append(f"{r.dir}: one period only, periodicity not established")
    return {"A": na, "B": nb, "B_minus_A": diff, "notes": list(dict.fromkeys(notes))}


# ----------------------------------------------------------------------------- output
def fnum(v, spec):
    return "–" if v is None else format(v, spec)


def markdown_table(res, labels):
    A, B, D = res["A"], res["B"], res["B_minus_A"]
    la, lb = labels
    rows = []
    for key in ("CL", "CM"):
        rows.append((f"{key} mean", A[key]["mean"], B[key]["mean"], D[key]["mean"], "+.5f"))
        rows.append((f"{key} amplitude (1st harmonic)", A[key]["amplitude"], B[key]["amplitude"],
                     D[key]["amplitude"], ".5f"))
        rows.append((f"{key} phase vs α (deg)", A[key]["phase_deg"], B[key]["phase_deg"],
                     D[key]["phase_deg"], "+.2f"))
    for k, lab in (("mean", "mean Cp"), ("max_alpha", "max α, φ=90°"), ("min_alpha", "min α, φ=270°")):
        sa = (A["shock_upper"] or {}).get(k)
        sb = (B["shock_upper"] or {}).get(k)
        rows.append((f"upper shock x/c, {lab}", sa and sa["x"], sb and sb["x"],
                     D["shock_upper_x"][k], ".4f"))
    rows.append(("seconds per period", A["seconds_per_period"], B["seconds_per_period"],
                 None if A["seconds_per_period"] is None or B["seconds_per_period"] is None
                 else B["seconds_per_period"] - A["seconds_per_period"], ".1f"))
    rows.append(("inner cycles per step", A["mean_inner_cycles"], B["mean_inner_cycles"],
                 B["mean_inner_cycles"] - A["mean_inner_cycles"], ".1f"))
    ts = D["time_series"]
    for key in ("CL", "CM"):
        rows.append((f"max \\|Δ{key}(t)\\|, last period", None, None, ts[key]["max_abs"], ".3e"))
        rows.append((f"RMS Δ{key}(t), last period", None, None, ts[key]["rms"], ".3e"))
        rows.append((f"max \\|Δ{key}(t)\\| / {key} amplitude of {la}", None, None,
                     ts[key]["max_abs_over_amplitude_A"], ".3e"))
    lines = [f"| quantity | {la} | {lb} | {lb} − {la} |", "|---|---:|---:|---:|"]
    for name, va, vb, vd, spec in rows:
        lines.append(f"| {name} | {fnum(va, spec)} | {fnum(vb, spec)} | {fnum(vd, spec)} |")
    return "\n".join(lines)


def plot_loops(a, b, labels, path):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, key in zip(axes[:2], ("CL", "CM")):
        for run, lab, c, ls in ((a, labels[0], "C0", "-"), (b, labels[1], "C3", "--")):
            al, v = pu.loop_arrays(run, key)
            ax.plot(al, v, ls, marker="o", ms=2.5, color=c, label=lab)
        ax.set_xlabel("α (deg)")
        ax.set_ylabel(key)
        ax.set_title(f"{key}–α, last period")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    ax = axes[2]
    ref = a if a.N <= b.N else b  # the phases of last_period_on_common_phases
    phase = (ref.omega * ref.last("time")) % (2 * math.pi)
    phase[phase < 1e-9] = 2 * math.pi  # the last step ends the period
    o = np.argsort(phase)
    for key, c in (("CL", "C0"), ("CM", "C1")):
        ya, yb, _ = last_period_on_common_phases(a, b, key)
        ax.plot(np.degrees(phase[o]), (yb - ya)[o], ".-", color=c, label=f"Δ{key}")
    ax.axhline(0, color="0.5", lw=0.8)
    ax.set_xlabel("phase ωt (deg)")
    ax.set_xticks(range(0, 361, 90))
    ax.set_title(f"{labels[1]} − {labels[0]}, last period")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(f"{a.name}: {labels[0]} vs {labels[1]}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_cp(a, b, labels, path):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    titles = {"mean": "mean Cp", "re": "Cp first harmonic, in phase (re)",
              "im": "Cp first harmonic, out of phase (im)"}
    for run, lab, ls in ((a, labels[0], "-"), (b, labels[1], "--")):
        upper, lower, _ = pu.surface_sides(run)
        if upper is None:
            continue
        for ax, key in zip(axes, ("mean", "re", "im")):
            ax.plot(upper["x"], upper[key], ls, color="C0", lw=1.2, label=f"{lab}, upper")
            ax.plot(lower["x"], lower[key], ls, color="C1", lw=1.2, label=f"{lab}, lower")
    for ax, key in zip(axes, ("mean", "re", "im")):
        ax.set_xlabel("x/c")
        ax.set_title(titles[key])
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("Cp")
    axes[0].invert_yaxis()
    fig.suptitle(f"{a.name}: surface pressure harmonics, {labels[0]} (solid) vs {labels[1]} (dashed)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir_a")
    ap.add_argument("dir_b")
    ap.add_argument("--labels", metavar="A,B",
                    help="names of the two runs (default: their wall methods, or A,B if equal)")
    ap.add_argument("--out", metavar="OUTDIR", help="where to write the plots and compare.json "
                    "(default DIR_B)")
    ap.add_argument("--shock-window", type=pu.parse_window, default=pu.DEFAULT_SHOCK_WINDOW,
                    metavar="X0,X1", help="x/c range searched for the shock (default 0.1,0.9)")
    args = ap.parse_args(argv)

    a, b = pu.Run(args.dir_a), pu.Run(args.dir_b)
    if args.labels:
        labels = [s.strip() for s in args.labels.split(",")]
        if len(labels) != 2 or not all(labels):
            ap.error("--labels needs two names: A,B")
    elif a.method != b.method:
        labels = [a.method, b.method]
    else:
        labels = ["A", "B"]
    out = Path(args.out) if args.out else b.dir
    out.mkdir(parents=True, exist_ok=True)

    res = compare(a, b, args.shock_window)
    res["labels"] = {"A": labels[0], "B": labels[1]}
    res["shock_window"] = list(args.shock_window)

    print(f"{labels[0]} = {a.dir} ({a.method}), {labels[1]} = {b.dir} ({b.method})\n")
    print(markdown_table(res, labels) + "\n")
    for n in res["notes"]:
        print(f"note: {n}")
    plot_loops(a, b, labels, out / "compare.png")
    plot_cp(a, b, labels, out / "compare_cp.png")
    (out / "compare.json").write_text(json.dumps(res, indent=2) + "\n")
    print(f"\nwritten: {out / 'compare.png'}, {out / 'compare_cp.png'}, {out / 'compare.json'}")


if __name__ == "__main__":
    main()
