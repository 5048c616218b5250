#!/usr/bin/env python3
"""Plots and post-processing of an unsteady (forced pitching) stillgrid run.

Usage:
    plot_unsteady.py DIR [--shock-window X0,X1] [--quiet]

DIR is the output directory of `stillgrid run CASE --output DIR` for an unsteady case.
It must hold history.csv and summary.json; cp_harmonics.csv and steady_history.csv are
used when present.  Written into DIR:

    loops.png         CL-alpha and CM-alpha loops of the last period (earlier periods faint)
    history.png       CL, CM, alpha vs t/T and the inner cycles per physical step
    cp_harmonics.png  mean Cp, in-phase (re) and out-of-phase (im) first harmonic vs x/c

and a summary is printed: the run parameters, the first-harmonic fit of CL and CM over the
last period, the per-period convergence (CL amplitude per period and max |CL(t) - CL(t-T)|
relative to the amplitude) and the upper-surface shock position.

Conventions (shared with compare_methods.py, which imports this module):
  * alpha(t) = alpha_mean + alpha_0 sin(omega t), omega = 2 pi / (steps_per_period * dt);
    step s is at t = s dt, so the last period is the last steps_per_period rows.
  * First harmonic: y(t) ~ a0 + a1 sin(omega t) + b1 cos(omega t) (least squares);
    amplitude = hypot(a1, b1), phase = atan2(b1, a1) in degrees, measured relative to the
    fitted phase of alpha (positive: leads the pitch motion, negative: lags it).
  * Cp(phi) = Cp_mean + Cp_re sin(phi) + Cp_im cos(phi); phi = 90 deg is max alpha.
  * Upper surface: faces whose normal points to +y in the chord frame (ny >= 0 for an
    airfoil at zero incidence).  The wall coordinates are rotated back into the chord frame
    when the chord line (leading edge to trailing edge, estimated from the faces) is not
    horizontal, as happens when the faces were recorded on a pitched grid.
  * Shock position: x/c of the steepest Cp rise (max dCp/dx, parabolic interpolation of the
    gradient peak) on the upper surface inside the shock window, by default 0.1 < x/c < 0.9.
    The aft limit keeps the trailing-edge pressure recovery, which is steeper than a weak
    shock on a coarse grid, out of the search.  Cp upstream of the rise is compared with the
    critical Cp* so that a mere compression is flagged as such.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GAMMA = 1.4
DEFAULT_SHOCK_WINDOW = (0.1, 0.9)


# ----------------------------------------------------------------------------- reading
def read_table(path):
    """A CSV file with a header row as a dict of float numpy arrays (non-numeric columns skipped)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    table = {}
    for key in rows[0]:
        try:
            table[key] = np.array([float(r[key]) for r in rows])
        except (TypeError, ValueError):
            continue
    return table


class Run:
    """The output directory of one unsteady run."""

    def __init__(self, directory):
        self.dir = Path(directory)
        self.summary = json.loads((self.dir / "summary.json").read_text())
        self.hist = read_table(self.dir / "history.csv")
        steady = self.dir / "steady_history.csv"
        self.steady = read_table(steady) if steady.exists() else None
        cp = self.dir / "cp_harmonics.csv"
        self.cp = read_table(cp) if cp.exists() else None

        s = self.summary
        self.name = s.get("case", self.dir.name)
        self.method = s.get("wall_method", "?")
        self.t = self.hist["time"]
        self.nsteps = len(self.t)
        self.N = int(s.get("steps_per_period", self.nsteps))
        if self.nsteps < self.N:
            raise ValueError(f"{self.dir}: {self.nsteps} steps, less than one period ({self.N})")
        if "dt" in s:
            self.dt = float(s["dt"])
        else:  # step s is at t = s dt
            self.dt = float(np.median(np.diff(self.t))) if self.nsteps > 1 else float(self.t[0])
        self.T = self.N * self.dt
        self.omega = 2 * math.pi / self.T
        self.periods_complete = self.nsteps // self.N
        if self.nsteps % self.N:
            print(f"warning: {self.dir}: {self.nsteps} steps is not a whole number of periods "
                  f"of {self.N}; the last period is the last {self.N} steps", file=sys.stderr)
        self.alpha_mean = float(s.get("alpha_deg", np.mean(self.hist["alpha_deg"][-self.N:])))

    def last(self, key):
        """Column `key` over the last period (the last N steps)."""
        return self.hist[key][-self.N:]

    def period_of_step(self):
        """0-based period index of every step (step s at t = s dt lies in period (s-1)//N)."""
        return (np.arange(self.nsteps)) // self.N

    def start_state(self):
        """(alpha, CL, CM) just before the last period starts: the previous step, or the steady
        start for a one-period run; None when neither is known."""
        if self.nsteps > self.N:
            i = self.nsteps - self.N - 1
            return self.hist["alpha_deg"][i], self.hist["CL"][i], self.hist["CM"][i]
        if self.steady is not None:
            return self.alpha_mean, self.steady["CL"][-1], self.steady["CM"][-1]
        return None


# ----------------------------------------------------------------------------- harmonics
def harmonic_fit(t, y, omega):
    """Least-squares a0, a1, b1 of y(t) = a0 + a1 sin(wt) + b1 cos(wt)."""
    A = np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return coef


def first_harmonic(t, y, omega, ref_phase_deg=0.0):
    """Mean, first-harmonic amplitude and phase (deg, relative to ref_phase_deg, in (-180, 180])
    of y over t, plus half the peak-to-peak range."""
    a0, a1, b1 = harmonic_fit(t, y, omega)
    phase = math.degrees(math.atan2(b1, a1)) - ref_phase_deg
    phase = (phase + 180.0) % 360.0 - 180.0
    if phase == -180.0:
        phase = 180.0
    phase = round(phase, 6) + 0.0  # 1e-6 deg is far below the resolution; avoids "-0.00"
    return {"mean": float(a0), "amplitude": float(math.hypot(a1, b1)), "phase_deg": phase,
            "a1": float(a1), "b1": float(b1), "half_peak_to_peak": float((y.max() - y.min()) / 2)}


def last_period_harmonics(run):
    """First-harmonic fits of alpha, CL and CM over the last period; CL/CM phases relative to alpha."""
    t = run.last("time")
    alpha = first_harmonic(t, run.last("alpha_deg"), run.omega)
    ref = alpha["phase_deg"]
    return {"alpha": alpha,
            "CL": first_harmonic(t, run.last("CL"), run.omega, ref),
            "CM": first_harmonic(t, run.last("CM"), run.omega, ref)}


def period_convergence(run):
    """Per complete period: CL/CM mean and first-harmonic amplitude, and the periodicity error
    max |CL(t) - CL(t-T)| / CL amplitude (None for the first period)."""
    out = []
    t, cl, cm = run.hist["time"], run.hist["CL"], run.hist["CM"]
    for p in range(run.periods_complete):
        sl = slice(p * run.N, (p + 1) * run.N)
        fl = first_harmonic(t[sl], cl[sl], run.omega)
        fm = first_harmonic(t[sl], cm[sl], run.omega)
        change = None
        if p > 0:
            d = np.abs(cl[sl] - cl[p * run.N - run.N:p * run.N])
            change = float(d.max() / fl["amplitude"]) if fl["amplitude"] > 0 else float("inf")
        out.append({"period": p + 1, "CL_mean": fl["mean"], "CL_amplitude": fl["amplitude"],
                    "CL_half_p2p": fl["half_peak_to_peak"], "CM_mean": fm["mean"],
                    "CM_amplitude": fm["amplitude"], "CL_change_over_amplitude": change})
    return out


# ----------------------------------------------------------------------------- surface
def chord_frame(x, y):
    """Leading edge, unit chord direction and chord angle (deg) estimated from the wall face
    centres: trailing edge = midpoint of the two faces farthest aft, leading edge = midpoint of
    the two faces farthest from it (the faces on either side of the nose)."""
    aft = np.argsort(-x)[:2]
    te = np.array([x[aft].mean(), y[aft].mean()])
    fore = np.argsort(-np.hypot(x - te[0], y - te[1]))[:2]
    le = np.array([x[fore].mean(), y[fore].mean()])
    d = (te - le) / np.linalg.norm(te - le)
    return le, d, math.degrees(math.atan2(d[1], d[0]))


def surface_sides(run, chord=1.0):
    """Upper and lower surfaces from cp_harmonics.csv, each a dict of arrays sorted by x/c:
    x (x/c), mean, re, im.  Also returns the chord angle (deg) of the recorded faces."""
    cp = run.cp
    if cp is None:
        return None, None, 0.0
    x, y = cp["x"], cp["y"]
    le, d, angle = chord_frame(x, y)
    if abs(angle) > 1e-3:
        # Rotate into the chord frame about the leading-edge face; keep its x position.
        xs = le[0] + (x - le[0]) * d[0] + (y - le[1]) * d[1]
        ny = -cp["nx"] * d[1] + cp["ny"] * d[0]
    else:
        xs, ny = x, cp["ny"]
    sides = []
    for mask in (ny >= 0, ny < 0):
        o = np.argsort(xs[mask])
        sides.append({"x": xs[mask][o] / chord, "mean": cp["Cp_mean"][mask][o],
                      "re": cp["Cp_re"][mask][o], "im": cp["Cp_im"][mask][o]})
    return sides[0], sides[1], angle


def cp_at_phase(side, phi_deg):
    """Cp(phi) = Cp_mean + Cp_re sin(phi) + Cp_im cos(phi)."""
    p = math.radians(phi_deg)
    return side["mean"] + side["re"] * math.sin(p) + side["im"] * math.cos(p)


def critical_cp(mach, gamma=GAMMA):
    """Pressure coefficient at which the local flow is sonic."""
    if mach <= 0:
        return float("-inf")
    r = (2 + (gamma - 1) * mach ** 2) / (gamma + 1)
    return 2 / (gamma * mach ** 2) * (r ** (gamma / (gamma - 1)) - 1)


def shock_position(x, cp, window=DEFAULT_SHOCK_WINDOW, cp_star=None):
    """x/c of the steepest Cp rise inside `window`, or None when Cp does not rise there.
    Returns a dict: x (interpolated), max_dcpdx, cp_upstream (min Cp in the 3 faces ahead),
    supersonic_upstream (cp_upstream < Cp*, when cp_star is given)."""
    m = (x > window[0]) & (x < window[1])
    xs, cs = x[m], cp[m]
    if len(xs) < 3:
        return None
    g = np.diff(cs) / np.diff(xs)
    xm = 0.5 * (xs[1:] + xs[:-1])
    k = int(np.argmax(g))
    if g[k] <= 0:
        return None
    xk = xm[k]
    if 0 < k < len(g) - 1:
        # Vertex of the parabola through the three gradient samples around the peak.
        x0, x1, x2 = xm[k - 1:k + 2]
        g0, g1, g2 = g[k - 1:k + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (g1 - g0) + x1 * (g0 - g2) + x0 * (g2 - g1)) / den
        b = (x2 ** 2 * (g0 - g1) + x1 ** 2 * (g2 - g0) + x0 ** 2 * (g1 - g2)) / den
        if a < 0:
            xk = float(np.clip(-b / (2 * a), x0, x2))
    up = float(cs[max(0, k - 2):k + 1].min())
    res = {"x": float(xk), "max_dcpdx": float(g[k]), "cp_upstream": up}
    if cp_star is not None:
        res["supersonic_upstream"] = bool(up < cp_star)
    return res


def shock_positions(run, upper, window=DEFAULT_SHOCK_WINDOW):
    """Upper-surface shock for the mean Cp and at max (90 deg) and min (270 deg) alpha."""
    cps = critical_cp(float(run.summary.get("mach", 0)))
    return {"mean": shock_position(upper["x"], upper["mean"], window, cps),
            "max_alpha": shock_position(upper["x"], cp_at_phase(upper, 90), window, cps),
            "min_alpha": shock_position(upper["x"], cp_at_phase(upper, 270), window, cps)}


def fmt_shock(s):
    if s is None:
        return "none"
    flag = "" if s.get("supersonic_upstream", True) else " (no supersonic flow ahead: compression)"
    return f"x/c = {s['x']:.4f} (dCp/dx = {s['max_dcpdx']:.2f}){flag}"


# ----------------------------------------------------------------------------- plots
def loop_arrays(run, key):
    """alpha and `key` over the last period, preceded by the state just before it (closed loop)."""
    a, v = run.last("alpha_deg"), run.last(key)
    st = run.start_state()
    if st is not None:
        a = np.concatenate([[st[0]], a])
        v = np.concatenate([[st[1] if key == "CL" else st[2]], v])
    return a, v


def plot_loops(run, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    last = int(run.period_of_step().max())
    earlier = slice(0, run.nsteps - run.N)  # every step before the last period
    for ax, key in zip(axes, ("CL", "CM")):
        if run.nsteps > run.N:
            ax.plot(run.hist["alpha_deg"][earlier], run.hist[key][earlier], color="0.6", lw=0.8,
                    alpha=0.6, label="earlier periods")
        a, v = loop_arrays(run, key)
        ax.plot(a, v, "-o", ms=3, color="C0", label=f"period {last + 1} (last)")
        start = "steady start" if run.nsteps == run.N else "start of last period"
        ax.plot(a[0], v[0], "s", color="C3", ms=6, label=start)
        if len(a) > 2:
            ax.annotate("", xy=(a[2], v[2]), xytext=(a[1], v[1]),
                        arrowprops={"arrowstyle": "->", "color": "C3", "lw": 1.5})
        ax.set_xlabel("α (deg)")
        ax.set_ylabel(key)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    s = run.summary
    fig.suptitle(f"{run.name} ({run.method}): M = {s.get('mach')}, k = {s.get('reduced_frequency')}, "
                 f"{run.N} steps/period, {run.periods_complete} period(s)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_history(run, path):
    tT = run.t / run.T
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for ax, key in zip(axes.flat[:3], ("CL", "CM", "alpha_deg")):
        ax.plot(tT, run.hist[key], ".-", ms=3)
        ax.set_ylabel("α (deg)" if key == "alpha_deg" else key)
    ax = axes[1, 1]
    ax.bar(tT, run.hist["inner_cycles"], width=0.8 / run.N, color="C1")
    ax.set_ylabel("inner cycles per step", color="C1")
    if "inner_drop_orders" in run.hist:
        tw = ax.twinx()
        tw.plot(tT, run.hist["inner_drop_orders"], ".", ms=3, color="C2")
        tw.set_ylabel("inner residual drop (orders)", color="C2")
    for ax in axes.flat:
        for p in range(1, run.periods_complete + 1):
            ax.axvline(p, color="0.7", lw=0.8, ls="--")
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t / T")
    fig.suptitle(f"{run.name} ({run.method}): time history, "
                 f"{np.mean(run.hist['inner_cycles']):.1f} inner cycles/step on average")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_cp_harmonics(run, upper, lower, path, shocks=None):
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5))
    titles = {"mean": "mean Cp", "re": "Cp first harmonic, in phase (re)",
              "im": "Cp first harmonic, out of phase (im)"}
    for ax, key in zip(axes, ("mean", "re", "im")):
        for side, lab, c in ((upper, "upper", "C0"), (lower, "lower", "C1")):
            ax.plot(side["x"], side[key], ".-", ms=3, color=c, label=lab)
        ax.set_xlabel("x/c")
        ax.set_title(titles[key])
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    if shocks and shocks["mean"]:
        axes[0].axvline(shocks["mean"]["x"], color="C0", ls=":", lw=1, label="upper shock")
        axes[0].legend(fontsize=8)
    axes[0].set_ylabel("Cp")
    axes[0].invert_yaxis()
    fig.suptitle(f"{run.name} ({run.method}): Cp(t) ≈ Cp_mean + Cp_re sin ωt + Cp_im cos ωt, last period")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ----------------------------------------------------------------------------- main
def print_summary(run, harm, conv, shocks, angle):
    s = run.summary
    print(f"{run.name}: {run.method}, M = {s.get('mach')}, alpha_mean = {run.alpha_mean} deg, "
          f"k = {s.get('reduced_frequency')}")
    print(f"  {run.N} steps/period, {run.periods_complete} period(s), dt = {run.dt:.6g}, "
          f"T = {run.T:.6g}, omega = {run.omega:.6g}")
    ic = run.hist["inner_cycles"]
    print(f"  inner cycles/step: mean {ic.mean():.1f}, min {int(ic.min())}, max {int(ic.max())}; "
          f"{s.get('seconds_per_period', float('nan')):.1f} s/period")
    a = harm["alpha"]
    print(f"  alpha fit (last period): mean {a['mean']:.4f}, amplitude {a['amplitude']:.4f} deg, "
          f"phase {a['phase_deg']:+.2f} deg")
    for key in ("CL", "CM"):
        h = harm[key]
        print(f"  {key} (last period): mean {h['mean']:+.5f}, first-harmonic amplitude "
              f"{h['amplitude']:.5f} (half peak-to-peak {h['half_peak_to_peak']:.5f}), "
              f"phase vs alpha {h['phase_deg']:+.2f} deg")
    print("  per-period convergence:")
    print("    period   CL mean     CL ampl    CL half-p2p  CM ampl    max|CL(t)-CL(t-T)|/ampl")
    for c in conv:
        ch = "-" if c["CL_change_over_amplitude"] is None else f"{c['CL_change_over_amplitude']:.3e}"
        print(f"    {c['period']:>6}  {c['CL_mean']:+.6f}  {c['CL_amplitude']:.6f}   "
              f"{c['CL_half_p2p']:.6f}     {c['CM_amplitude']:.6f}   {ch}")
    if len(conv) < 2:
        print("    (one period only: periodicity cannot be checked)")
    if shocks is not None:
        if abs(angle) > 1e-3:
            print(f"  note: the wall faces in cp_harmonics.csv lie on a chord at {angle:+.3f} deg; "
                  "rotated back to the chord frame")
        for k, lab in (("mean", "mean Cp"), ("max_alpha", "max alpha (phi = 90)"),
                       ("min_alpha", "min alpha (phi = 270)")):
            print(f"  upper-surface shock, {lab}: {fmt_shock(shocks[k])}")


def parse_window(text):
    lo, hi = (float(v) for v in text.split(","))
    if not lo < hi:
        raise argparse.ArgumentTypeError("need X0 < X1")
    return lo, hi


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="output directory of an unsteady run")
    ap.add_argument("--shock-window", type=parse_window, default=DEFAULT_SHOCK_WINDOW,
                    metavar="X0,X1", help="x/c range searched for the shock (default 0.1,0.9)")
    ap.add_argument("--quiet", action="store_true", help="write the plots, print only their names")
    args = ap.parse_args(argv)

    run = Run(args.dir)
    harm = last_period_harmonics(run)
    conv = period_convergence(run)
    upper, lower, angle = surface_sides(run)
    shocks = shock_positions(run, upper, args.shock_window) if upper is not None else None

    files = [run.dir / "loops.png", run.dir / "history.png"]
    plot_loops(run, files[0])
    plot_history(run, files[1])
    if upper is not None:
        files.append(run.dir / "cp_harmonics.png")
        plot_cp_harmonics(run, upper, lower, files[2], shocks)
    if not args.quiet:
        print_summary(run, harm, conv, shocks, angle)
    print("plots: " + ", ".join(str(f) for f in files))


if __name__ == "__main__":
    main()
