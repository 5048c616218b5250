#!/usr/bin/env python3
"""Strong and weak scaling model of a distributed stillgrid run (docs/cluster.md).

A W-cycle's time on P ranks is compute + halo:
  compute = t_cell * (N / P) * work                       (work: the cycle in fine-cycle units)
  halo    = sum over levels l of rounds_l * k * (alpha + bytes_l / bandwidth)
where a rank holds a box of m = N/P cells (side s = m^(1/3)), k faces of it border another rank,
rounds_l is the number of halo exchanges the W-cycle makes on level l (counted from the code:
7 per RK cycle, 3 per residual evaluation of a transfer, 1 per prolongation; visits gamma^l), and
bytes_l = s_l^2 * 2 ghost layers * 4.4 arrays (the mix of 5-variable and 3-direction exchanges)
* 8 bytes with s_l = s / 2^l. alpha is the latency of one message, bandwidth that of one rank.
The coarse levels' share of the halo grows as the boxes shrink: their rounds are as many as the
fine level's (more, for a W-cycle) but carry few cells, so they are latency-bound.

Usage: scripts/scaling_model.py [--t-cell 1.5e-6] [--alpha 2e-6] [--bandwidth 5e9] [--cells 1e7]
"""
import argparse


def rounds(levels, gamma=2, post=1):
    """Halo exchange rounds per W-cycle on each level (as multigrid.cpp and rk.cpp make them)."""
    out = []
    for l in range(levels):
        per_visit = 7 * (1 + post) + 3 + 3 + 1 if l + 1 < levels else 7
        out.append(gamma**l * per_visit)
    return out


def work(levels, gamma=2, post=1, coarsen=8.0):
    """The W-cycle's cost in fine RK cycles (Multigrid::cycle_work)."""
    return sum(gamma**l / coarsen**l * (1 if l + 1 == levels else 1 + post) for l in range(levels))


def cycle_time(N, P, a):
    m = N / P
    s = m ** (1 / 3)
    k = 0 if P == 1 else min(6, P - 1)
    comp = a.t_cell * m * work(a.levels)
    # The ordered reductions gather every part's partial on every rank: log2(P) latencies each,
    # one residual norm per RK cycle on the fine level and a load sum per cycle.
    import math
    gathers = (1 + 1) * 2 if P > 1 else 0
    comp += gathers * math.log2(max(P, 1)) * a.alpha
    halo = 0.0
    for l, r in enumerate(rounds(a.levels)):
        sl = max(1.0, s / 2**l)
        halo += r * k * (a.alpha + sl * sl * 2 * 4.4 * 8 / a.bandwidth)
    return comp, halo


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--t-cell", type=float, default=1.5e-6,
                   help="seconds per cell per fine RK cycle (3D, one core)")
    p.add_argument("--alpha", type=float, default=2e-6, help="latency per message, s")
    p.add_argument("--bandwidth", type=float, default=5e9, help="bytes per second per rank")
    p.add_argument("--cells", type=float, default=1e7)
    p.add_argument("--levels", type=int, default=4)
    p.add_argument("--weak-cells", type=float, default=1e5, help="cells per rank (weak scaling)")
    a = p.parse_args()
    print(f"W-cycle, {a.levels} levels: {sum(rounds(a.levels))} halo rounds, work "
          f"{work(a.levels):.3f} fine cycles; t_cell {a.t_cell:.3g} s, alpha {a.alpha:.3g} s, "
          f"bandwidth {a.bandwidth:.3g} B/s")
    t1 = sum(cycle_time(a.cells, 1, a))
    print(f"\nstrong scaling, {a.cells:.3g} cells")
    print(f"{'ranks':>6} {'cells/rank':>11} {'cycle s':>9} {'halo %':>7} {'efficiency':>10}")
    below = None
    for P in [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1000]:
        c, h = cycle_time(a.cells, P, a)
        e = t1 / (P * (c + h))
        if below is None and e < 0.8:
            below = P
        print(f"{P:>6} {a.cells / P:>11.0f} {c + h:>9.4f} {100 * h / (c + h):>7.1f} {e:>10.2f}")
    print(f"efficiency below 80 % from {below} ranks" if below else "efficiency >= 80 % to 1000")
    print(f"\nweak scaling, {a.weak_cells:.3g} cells per rank")
    base = sum(cycle_time(a.weak_cells, 1, a))
    for P in [1, 8, 64, 512, 1000]:
        c, h = cycle_time(a.weak_cells * P, P, a)
        print(f"{P:>6} ranks: efficiency {base / (c + h):.2f}")


if __name__ == "__main__":
    main()
