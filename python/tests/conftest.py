import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))

# A small NACA 0012 grid: a few seconds per run.
SMALL_AIRFOIL = {"grid.ni": 64, "grid.nj": 16, "grid.n_wake": 8, "multigrid.levels": 2,
                 "output.cgns": False}


@pytest.fixture(scope="session")
def root():
    os.chdir(ROOT)
    return ROOT
