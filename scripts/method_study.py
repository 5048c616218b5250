#!/usr/bin/env python3
"""The two wall methods side by side over a set of motions (docs/validation.md §3b, §3c).

Usage:
    method_study.py [--case cases/naca0012_ct5] [--out results/method_study] [--rerun]
                    [--runs pitch0.5,pitch1,pitch2.5,pitch5,camber,bending]
                    [--methods moving-grid,transpiration[,transpiration2]] [--set KEY=VALUE ...]

For every run name the case is run once per wall method (the first of --methods the reference),
on the same grid and time step (stillgrid run CASE -q --set ...), and every other method is
compared with the reference by compare_methods.py.  --set settings apply to every run.  Names:

    pitch<A>   rigid pitch about the quarter chord, alpha_0 = A degrees (the CT5 frequency)
    camber     no pitch; the parabolic camber mode of amplitude 0.01 chord (motion.mode=camber)
    bending    no pitch; the chordwise bending mode (x - 0.25)^2 of amplitude 0.02 chord

Runs already present (summary.json) are kept unless --rerun.  Written into OUT:
    study.json         per run and method: the CL/CM harmonics of both and the differences
    study.md           the Markdown table of docs/validation.md
    amplitude.png      relative CL/CM amplitude difference and phase difference vs alpha_0
"""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
METHODS = ("moving-grid", "transpiration")


def settings(name):
    """The --set list of a run name."""
    if name.startswith("pitch"):
        return [f"motion.pitch_amp_deg={float(name[5:])}"]
    if name == "camber":
        return ["motion.pitch_amp_deg=0", "motion.mode=camber", "motion.mode_amp=0.01"]
    if name == "bending":
        return ["motion.pitch_amp_deg=0", "motion.mode=bending", "motion.mode_amp=0.02"]
    sys.exit(f"method_study.py: unknown run name '{name}' (pitch<deg>, camber or bending)")


def run(exe, case, out, name, method, rerun, extra):
    d = out / f"{name}_{method}"
    if (d / "summary.json").exists() and not rerun:
        return d
    cmd = [str(exe), "run", str(case), "-q", "--output", str(d), "--set", f"wall.method={method}"]
    for s in settings(name) + extra:
        cmd += ["--set", s]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return d


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default=str(ROOT / "cases/naca0012_ct5"))
    ap.add_argument("--out", default=str(ROOT / "results/method_study"))
    ap.add_argument("--runs", default="pitch0.5,pitch1,pitch2.5,pitch5,camber,bending")
    ap.add_argument("--methods", default=",".join(METHODS),
                    help="wall methods, the first the reference (default: %(default)s)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a setting for every run (repeatable)")
    ap.add_argument("--exe", default=str(ROOT / "build/stillgrid"))
    ap.add_argument("--rerun", action="store_true")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    methods = args.methods.split(",")
    ref, others = methods[0], methods[1:]
    if not others:
        sys.exit("method_study.py: --methods needs a reference and at least one other method")
    study = {}
    for name in args.runs.split(","):
        dirs = {m: run(args.exe, args.case, out, name, m, args.rerun, args.set) for m in methods}
        study[name] = {}
        for m in others:
            cmp_dir = out / f"{name}_compare" if m == "transpiration" else out / f"{name}_{m}_compare"
            subprocess.run([sys.executable, str(ROOT / "scripts/compare_methods.py"),
                            str(dirs[ref]), str(dirs[m]), "--labels", f"{ref},{m}", "--out",
                            str(cmp_dir)], check=True, stdout=subprocess.DEVNULL)
            res = json.loads((cmp_dir / "compare.json").read_text())
            summ = [json.loads((dirs[k] / "summary.json").read_text()) for k in (ref, m)]
            res["periods"] = [s.get("periods") for s in summ]
            res["periodic"] = [s.get("periodic") for s in summ]
            study[name][m] = res
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")

    rows = ["| run | method | periods (ref, method) | CL amp ref | CL amp: method/ref − 1 "
            "| CL phase method − ref (deg) | CM amp ref | CM amp: method/ref − 1 "
            "| CM phase method − ref (deg) | shock x/c method − ref (mean Cp) "
            "| max\\|ΔCM(t)\\| / CM amp |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, per in study.items():
        for m, r in per.items():
            A, D = r["A"], r["B_minus_A"]
            shock = D["shock_upper_x"].get("mean")
            rows.append(
                f"| {name} | {m} | {r['periods'][0]}, {r['periods'][1]} "
                f"| {A['CL']['amplitude']:.5f} "
                f"| {D['CL']['amplitude'] / A['CL']['amplitude']:+.2%} "
                f"| {D['CL']['phase_deg']:+.2f} "
                f"| {A['CM']['amplitude']:.5f} | {D['CM']['amplitude'] / A['CM']['amplitude']:+.1%} "
                f"| {D['CM']['phase_deg']:+.1f} | {'—' if shock is None else f'{shock:+.4f}'} "
                f"| {D['time_series']['CM']['max_abs_over_amplitude_A']:.3f} |")
    table = "\n".join(rows)
    (out / "study.md").write_text(table + "\n")
    print(table)

    pitch = sorted((float(n[5:]), per) for n, per in study.items() if n.startswith("pitch"))
    if len(pitch) >= 2:
        amp = [a for a, _ in pitch]
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        for m, ls in zip(others, ("-", "--", ":")):
            for key, c in (("CL", "C0"), ("CM", "C1")):
                r = [per[m] for _, per in pitch]
                rel = [abs(x["B_minus_A"][key]["amplitude"] / x["A"][key]["amplitude"]) for x in r]
                ax[0].loglog(amp, rel, "o" + ls, color=c, label=f"{m}: |Δ{key} amplitude| / ref")
                ax[1].plot(amp, [x["B_minus_A"][key]["phase_deg"] for x in r], "o" + ls, color=c,
                           label=f"{m}: {key} phase − ref")
        ax[0].axhline(0.05, color="k", lw=0.8, ls=":")
        ax[0].set_xlabel("pitch amplitude α₀ (deg)")
        ax[0].set_ylabel("relative amplitude difference")
        ax[0].grid(True, which="both", alpha=0.3)
        ax[0].legend(fontsize=7)
        ax[1].set_xlabel("pitch amplitude α₀ (deg)")
        ax[1].set_ylabel("phase difference (deg)")
        ax[1].grid(True, alpha=0.3)
        ax[1].legend(fontsize=7)
        fig.suptitle(f"{', '.join(others)} against {ref}, NACA 0012 M 0.755 k 0.0814")
        fig.tight_layout()
        fig.savefig(out / "amplitude.png", dpi=120)
        print(f"written: {out / 'amplitude.png'}")
    print(f"written: {out / 'study.json'}, {out / 'study.md'}")
    ok = all(math.isfinite(r["A"]["CL"]["amplitude"]) for per in study.values() for r in per.values())
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
