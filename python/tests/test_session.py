"""The wall arrays of a Session against each other and against the integrated loads."""
import numpy as np
import pytest

import stillgrid
from conftest import SMALL_AIRFOIL


@pytest.fixture(scope="module")
def steady(root):
    s = stillgrid.Session("cases/naca0012_steady", dict(SMALL_AIRFOIL, **{"solver.max_cycles": 30}))
    s.solve_steady()
    return s


def test_faces_are_quads_of_the_wall_nodes(steady):
    nodes, quads, surf = steady.wall_nodes(), steady.wall_quads(), steady.surface()
    assert quads.shape == (len(surf["cp"]), 4)
    assert quads.min() >= 0 and quads.max() == len(nodes) - 1  # every node belongs to a face
    # The centre of each face is the mean of its four nodes (as the solver computes it).
    np.testing.assert_allclose(nodes[quads].mean(axis=1), surf["centres"], atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(surf["normals"], axis=1), 1, atol=1e-14)
    assert np.all(surf["areas"] > 0)


def test_face_forces_sum_to_the_loads(steady):
    surf, f = steady.surface(), steady.forces()
    np.testing.assert_allclose(surf["forces"].sum(axis=0), f["force"], rtol=1e-12, atol=1e-15)
    # A generalised force for a uniform translation is the force along it.
    m = len(surf["cp"])
    for d in range(3):
        e = np.zeros((m, 3))
        e[:, d] = 1
        (q,) = steady.generalised_forces([e])
        assert q == pytest.approx(f["force"][d], rel=1e-12, abs=1e-15)


def test_steady_history(steady):
    h = steady.steady_history()
    assert h.shape == (30, 5)
    assert np.all(np.diff(h[:, 0]) == 1)
    assert h[-1, 2] == steady.forces()["CL"]
