#!/usr/bin/python3
"""Multigrid convergence against the grid size (docs/performance.md, "Grid-independent
convergence"): runs a case on a family of grids, one more multigrid level per refinement, and
prints per grid the cycles to the case's residual drop, the mean rate per cycle, the CPU seconds
and the CPU seconds per order per cell.

    OMP_NUM_THREADS=1 /usr/bin/python3 scripts/mg_family.py                      # NACA 0012, 96x24 .. 768x192
    OMP_NUM_THREADS=1 /usr/bin/python3 scripts/mg_family.py --grids 1536x384:8 --cycles 20
    OMP_NUM_THREADS=1 /usr/bin/python3 scripts/mg_family.py --case cases/agard445 --wing 0,1,2

`--cycles N` stops each run after N cycles (the rate is then the mean over those cycles); extra
`--set` options go to every run. CPU time is that of the solver process (children's rusage).
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(case, sets, out, exe):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [exe, "run", case, "--output", out]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    summary = {}
    if os.path.exists(os.path.join(out, "summary.json")):
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    rows = []
    hist = os.path.join(out, "history.csv")
    if os.path.exists(hist):
        with open(hist) as f:
            rows = list(csv.DictReader(f))
    return p.returncode, cpu, summary, rows, p.stderr.strip().splitlines()[-1:] if p.returncode == 3 else []


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default=os.path.join(ROOT, "cases/naca0012_steady"))
    ap.add_argument("--grids", default="96x24:4,192x48:5,384x96:6,768x192:7",
                    help="NIxNJ:LEVELS,... (2D C grids)")
    ap.add_argument("--wing", default="", help="wing refinements, e.g. 0,1,2 (levels 3 each)")
    ap.add_argument("--cycles", type=int, default=0, help="stop after N cycles (0: to the drop)")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build/stillgrid"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results/mg_family"))
    a = ap.parse_args()
    runs = []
    if a.wing:
        for r in a.wing.split(","):
            # the steady start only: the coupled stage is cut to its first step
            runs.append((f"refinement {r}", [f"grid.refinement={r}", "aeroelastic.duration=1e-9"]))
    else:
        for g in a.grids.split(","):
            size, levels = g.split(":")
            ni, nj = size.split("x")
            runs.append((size, [f"grid.ni={ni}", f"grid.nj={nj}", f"multigrid.levels={levels}"]))
    print("| grid | cells | levels | cycles | orders | rate per cycle | CPU s | CPU µs per order per cell |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, sets in runs:
        extra = list(a.sets)
        if a.cycles > 0:
            extra.append(f"solver.max_cycles={a.cycles}")
        out = os.path.join(a.out, name.replace(" ", "_"))
        rc, cpu, s, rows, err = run(a.case, sets + extra, out, a.exe)
        if rc not in (0, 2) or not s:
            print(f"| {name} | | | diverged (exit {rc}) {' '.join(err)} | | | {cpu:.1f} | |")
            sys.stdout.flush()
            continue
        cycles, orders, cells = s["cycles"], s["residual_drop_orders"], s["cells"]
        rate = 10 ** (-orders / cycles) if cycles else float("nan")
        per = cpu / max(orders, 1e-9) / cells * 1e6
        print(f"| {name} | {cells} | {s['multigrid_levels']} | {cycles}{'' if s['converged'] else ' (stopped)'} "
              f"| {orders:.2f} | {rate:.3f} | {cpu:.1f} | {per:.2f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
