"""scripts/compare_surface.py: where two wall-pressure solutions differ, by chord and span band."""
import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("compare_surface", ROOT / "scripts" / "compare_surface.py")
cs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cs)


def _run(directory, cps):
    directory.mkdir()
    lines = ["x,y,z,nx,ny,nz,Cp,patch"]
    for k, cp in enumerate(cps):  # two stations, faces at x/c = 0, 0.5, 1 on each
        x, z = (k % 3) * 0.5, 0.1 * (k // 3)
        lines.append(f"{x},0,{z},0,1,0,{cp},wing")
    lines.append("5,0,0,0,1,0,9,farfield")  # another patch: ignored
    (directory / "surface.csv").write_text("\n".join(lines) + "\n")
    return str(directory)


def test_the_difference_is_placed_at_the_leading_edge(tmp_path, capsys, monkeypatch):
    a = _run(tmp_path / "a", [0.5, 0.0, 0.1, 0.4, 0.0, 0.1])
    b = _run(tmp_path / "b", [0.8, 0.0, 0.1, 0.7, 0.05, 0.1])  # 0.3 + 0.3 at x/c 0, 0.05 mid-chord
    monkeypatch.setattr("sys.argv", ["x", a, b, "--span", "0.2"])
    cs.main()
    out = capsys.readouterr().out
    assert "| chord 0.00-0.05 | 2 | 0.92 | 0.3000 |" in out
    assert "| chord 0.30-0.70 | 2 | 0.08 | 0.0250 |" in out
    assert "x/c 0.000, span 0.000, upper: Cp 0.5000 -> 0.8000" in out


def test_another_grid_is_refused(tmp_path, monkeypatch):
    a = _run(tmp_path / "a", [0.5, 0.0, 0.1, 0.4, 0.0, 0.1])
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "surface.csv").write_text("x,y,z,nx,ny,nz,Cp,patch\n0,0,0,0,1,0,0.1,wing\n")
    monkeypatch.setattr("sys.argv", ["x", a, str(tmp_path / "b")])
    with pytest.raises(SystemExit, match="not the same wall faces"):
        cs.main()


ws_spec = importlib.util.spec_from_file_location("wall_entropy", ROOT / "scripts" / "wall_entropy.py")
ws = importlib.util.module_from_spec(ws_spec)
ws_spec.loader.exec_module(ws)


def _entropy_run(directory, faces):
    """faces: (x, ny, entropy) at one span station."""
    directory.mkdir()
    lines = ["x,y,z,nx,ny,nz,Cp,entropy,patch"]
    lines += [f"{x},0,0,0,{ny},0,0,{e},wing" for x, ny, e in faces]
    (directory / "surface.csv").write_text("\n".join(lines) + "\n")
    return str(directory)


def test_wall_entropy_averages_each_band_and_surface_across_grids(tmp_path, capsys, monkeypatch):
    coarse = _entropy_run(tmp_path / "c", [(0, 1, 0.02), (0.5, 1, 0.01), (1, 1, 0.01),
                                           (0.5, -1, 0.004)])
    fine = _entropy_run(tmp_path / "f", [(0, 1, 0.01), (0.02, 1, 0.006), (0.4, 1, 0.005),
                                         (0.6, 1, 0.003), (1, 1, 0.002), (0.5, -1, 0.002)])
    monkeypatch.setattr("sys.argv", ["x", coarse, fine, "--labels", "coarse,fine"])
    ws.main()
    out = capsys.readouterr().out
    assert "| upper | 0.00-0.05 | +2.00e-02 | +8.00e-03 |" in out
    assert "| upper | 0.30-0.70 | +1.00e-02 | +4.00e-03 |" in out
    assert "| lower | 0.30-0.70 | +4.00e-03 | +2.00e-03 |" in out
    assert "| lower | 0.00-0.05 | – | – |" in out


def test_wall_entropy_needs_the_column(tmp_path, monkeypatch):
    old = tmp_path / "old"
    old.mkdir()
    (old / "surface.csv").write_text("x,y,z,nx,ny,nz,Cp,patch\n0,0,0,0,1,0,0.1,wing\n")
    monkeypatch.setattr("sys.argv", ["x", str(old)])
    with pytest.raises(SystemExit, match="no column 'entropy'"):
        ws.main()
