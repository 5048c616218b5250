#!/usr/bin/env python3
"""The AGARD 445.6 wing coupled to a modal structure integrated in Python.

The flow is stillgrid's (the built-in case `cases/agard445`); the structure is the one below: the
modal equations  xi'' + 2 zeta omega xi' + omega^2 xi = Q / m  integrated by BDF2 (BDF1 on the
first step) with a second-order predictor, updated after every inner cycle of the flow with
Aitken-relaxed generalised forces, as the built-in coupling does (docs/structure.md §3). It shows
the array interface an external structural code uses:

  session.wall_nodes()                 wall nodes (solver order), where the motion is set
  session.surface()["forces"]          pressure force per wall face (flow units)
  session.generalised_forces(shapes)   Q_i for shapes given per wall face
  session.set_wall_motion(d, v)        displacement and velocity per wall node
  session.couple(begin_step, update, end_step, save, restore)

    PYTHONPATH=build/python /usr/bin/python3 examples/agard445_python_structure.py \
        --set aeroelastic.duration=0.05

prints the generalised coordinates per step and, with --compare, the same run with the built-in
coupling and the largest difference.
"""
import argparse
import math
import sys

import numpy as np

import stillgrid


class PythonModalStructure:
    """Modal structure on the wall of a stillgrid Session, in SI units."""

    OMEGA_MIN = 0.1

    def __init__(self, session):
        setup = session.aeroelastic_setup()
        self.s = session
        self.length, self.a = setup["length"], setup["a"]
        self.time_unit = setup["time"]
        self.to_si = setup["pressure"] * self.length * self.length  # flow force -> N
        self.omega = np.array([2 * math.pi * f for f in setup["freq_hz"]])
        self.zeta = np.array(setup["damping"])
        self.mass = np.array(setup["gen_mass"])
        # Mode shapes at the wall nodes (grid units per unit xi) and faces (metres per unit xi):
        # here from the case's own spline; an external code would bring its own.
        self.phi_nodes, self.phi_faces = session.mode_shapes()
        n = len(self.omega)
        self.xi, self.xi_dot = np.array(setup["xi0"]), np.array(setup["xi_dot0"])
        self.xi_prev, self.xi_dot_prev = self.xi.copy(), self.xi_dot.copy()
        self.q_hist = np.zeros(n)  # the force of the last accepted step
        self.dt_prev, self.steps = 0.0, 0
        self.q = np.zeros(n)
        self.q_relaxed = None
        self.r_prev = None
        self.omega_relax = 1.0
        self.record = []

    # -- the modal equations ---------------------------------------------------------------
    def _weights(self):
        if self.steps == 0 or not self.dt_prev > 0:
            return 1.0, -1.0, 0.0
        r = self.dt / self.dt_prev
        return (1 + 2 * r) / (1 + r), -(1 + r), r * r / (1 + r)

    def _solve(self, q):
        a0, a1, a2 = self._weights()
        alpha = a0 / self.dt
        r1 = -(a1 * self.xi + a2 * self.xi_prev) / self.dt
        r2 = -(a1 * self.xi_dot + a2 * self.xi_dot_prev) / self.dt + q / self.mass
        c = alpha + 2 * self.zeta * self.omega
        det = alpha * c + self.omega * self.omega
        return (r1 * c + r2) / det, (alpha * r2 - self.omega * self.omega * r1) / det

    def _set_wall(self, xi, xi_dot):
        d = np.zeros_like(self.phi_nodes[0])
        v = np.zeros_like(self.phi_nodes[0])
        scale = self.length / self.a
        for m in range(len(xi)):
            d += (1.0 * xi[m]) * self.phi_nodes[m]
            v += (scale * xi_dot[m]) * self.phi_nodes[m]
        self.s.set_wall_motion(d, v)

    # -- the hooks the flow solver calls --------------------------------------------------------
    def begin_step(self, t, dt):
        self.dt = dt * self.time_unit
        acc = self.q_hist / self.mass - 2 * self.zeta * self.omega * self.xi_dot \
            - self.omega * self.omega * self.xi
        pred = self.xi + self.dt * self.xi_dot + 0.5 * self.dt * self.dt * acc
        pred_dot = self.xi_dot + self.dt * acc
        self.pending = (pred, pred_dot)
        self.r_prev = None
        self._set_wall(pred, pred_dot)

    def update(self):
        self.q = np.array(self.s.generalised_forces(self.phi_faces)) * self.to_si
        if self.q_relaxed is None:
            self.q_relaxed = self.q.copy()
        full, _ = self._solve(self.q)
        held, _ = self._solve(self.q_relaxed)
        r = full - held
        if self.r_prev is not None:
            dr = r - self.r_prev
            num, den = 0.0, 0.0
            for m in range(len(r)):  # in mode order, as the built-in coupling sums
                num += self.r_prev[m] * dr[m]
                den += dr[m] * dr[m]
            if den > 0:
                self.omega_relax = min(max(-self.omega_relax * num / den, self.OMEGA_MIN), 1.0)
        self.r_prev = r
        self.q_relaxed = self.q_relaxed + self.omega_relax * (self.q - self.q_relaxed)
        xi, xi_dot = self._solve(self.q_relaxed)
        self.pending = (xi, xi_dot)
        self.pending_q = self.q_relaxed.copy()
        self._set_wall(xi, xi_dot)
        change, size = np.max(np.abs(r)), np.max(np.abs(xi))
        return change / size if size > 0 else change

    def end_step(self):
        self.xi_prev, self.xi_dot_prev = self.xi, self.xi_dot
        self.xi, self.xi_dot = self.pending
        self.q_hist = self.pending_q
        self.dt_prev, self.steps = self.dt, self.steps + 1
        self.record.append(np.concatenate([self.xi, self.xi_dot, self.q]))

    def couple(self):
        self.s.couple(begin_step=self.begin_step, update=self.update, end_step=self.end_step)


def run_python_structure(case, overrides, steps=None, checkpoint=None):
    """The case with the Python structure: the records (xi, xi_dot, Q per step) and the CL."""
    s = stillgrid.Session(case, overrides)
    if checkpoint:
        s.read_checkpoint(checkpoint)  # a converged steady flow written by write_checkpoint
    else:
        s.solve_steady()
    st = PythonModalStructure(s)
    st.couple()
    s.start_unsteady()
    n = steps or s.aeroelastic_setup()["steps"]
    cl = [s.step()["CL"] for _ in range(n)]
    return np.array(st.record), np.array(cl)


def run_builtin(case, overrides, steps=None, checkpoint=None):
    """The same case with the built-in coupling."""
    s = stillgrid.Session(case, overrides)
    if checkpoint:
        s.read_checkpoint(checkpoint)
    else:
        s.solve_steady()
    s.start_unsteady()
    n = steps or s.aeroelastic_setup()["steps"]
    rows = [s.step() for _ in range(n)]
    return np.array([r["structure"] for r in rows]), np.array([r["CL"] for r in rows])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--case", default="cases/agard445")
    p.add_argument("--set", action="append", default=[], dest="overrides")
    p.add_argument("--compare", action="store_true", help="also run the built-in coupling")
    a = p.parse_args()
    rec, cl = run_python_structure(a.case, a.overrides)
    n = rec.shape[1] // 3
    for k, (row, c) in enumerate(zip(rec, cl)):
        print(f"step {k + 1}: CL = {c:.6f} " + " ".join(f"xi{m + 1}={row[m]:.6e}" for m in range(n)))
    if a.compare:
        ref, _ = run_builtin(a.case, a.overrides)
        scale = np.max(np.abs(ref[:, :n]), axis=0)
        print("largest difference of xi from the built-in coupling, relative per mode:",
              np.max(np.abs(rec[:, :n] - ref[:, :n]), axis=0) / scale)


if __name__ == "__main__":
    sys.exit(main())
