"""A structure integrated in Python (examples/agard445_python_structure.py) against the built-in
coupling, and a checkpoint round trip of a coupled run."""
import numpy as np
import pytest

import stillgrid
from agard445_python_structure import run_builtin, run_python_structure

CASE = "cases/agard445"
OVER = ["aeroelastic.duration=0.008", "output.cgns=false"]  # 5 physical steps


@pytest.fixture(scope="module")
def steady_checkpoint(root, tmp_path_factory):
    path = str(tmp_path_factory.mktemp("agard") / "steady.bin")
    s = stillgrid.Session(CASE, OVER)
    r = s.solve_steady()
    assert r["converged"]
    s.write_checkpoint(path)
    return path


def test_python_structure_gives_the_builtin_histories(steady_checkpoint):
    py, cl_py = run_python_structure(CASE, OVER, checkpoint=steady_checkpoint)
    ref, cl_ref = run_builtin(CASE, OVER, checkpoint=steady_checkpoint)
    assert py.shape == ref.shape == (5, 12)
    n = 4
    # Per mode, relative to the mode's largest value: the two integrate the same equations with
    # the same relaxation, so only the order of floating-point sums may differ.
    scale = np.max(np.abs(ref), axis=0)
    err = np.max(np.abs(py - ref), axis=0) / scale
    print("relative difference per column (xi, xi_dot, Q):", err)
    assert np.all(err[:n] < 1e-9)
    assert np.all(err < 1e-8)
    np.testing.assert_allclose(cl_py, cl_ref, rtol=1e-9, atol=1e-12)
    assert abs(ref[-1, 0]) > 1e-6  # the wing did move


def test_checkpoint_continues_bit_for_bit(steady_checkpoint, tmp_path):
    a = stillgrid.Session(CASE, OVER)
    a.read_checkpoint(steady_checkpoint)
    a.step()
    a.step()
    a.write_checkpoint(str(tmp_path / "step2.bin"))
    third = a.step()
    b = stillgrid.Session(CASE, OVER)
    b.read_checkpoint(str(tmp_path / "step2.bin"))
    assert b.steps_done == 2 and len(b.history()) == 2
    again = b.step()
    assert again["structure"] == third["structure"]
    assert again["CL"] == third["CL"]


def test_checkpoint_of_another_case_is_refused(steady_checkpoint):
    s = stillgrid.Session(CASE, OVER + ["solver.cfl=4"])
    with pytest.raises(stillgrid.InputError, match="solver.cfl"):
        s.read_checkpoint(steady_checkpoint)
