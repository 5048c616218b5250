"""scripts/compare_surface.py (where two wall-pressure solutions differ, by chord and span band) and
scripts/wall_entropy.py (the wall's entropy error per band, across grids)."""
import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


cs = _script("compare_surface")
ws = _script("wall_entropy")


def _output(script, monkeypatch, capsys, *argv):
    monkeypatch.setattr("sys.argv", ["x", *argv])
    script.main()
    return capsys.readouterr().out


def _write(directory, lines):
    directory.mkdir()
    (directory / "surface.csv").write_text("\n".join(lines) + "\n")
    return str(directory)


def _run(directory, cps):
    lines = ["x,y,z,nx,ny,nz,Cp,patch"]
    for k, cp in enumerate(cps):  # two stations, faces at x/c = 0, 0.5, 1 on each
        x, z = (k % 3) * 0.5, 0.1 * (k // 3)
        lines.append(f"{x},0,{z},0,1,0,{cp},wing")
    lines.append("5,0,0,0,1,0,9,farfield")  # another patch: ignored
    return _write(directory, lines)


def test_the_difference_is_placed_at_the_leading_edge(tmp_path, capsys, monkeypatch):
    a = _run(tmp_path / "a", [0.5, 0.0, 0.1, 0.4, 0.0, 0.1])
    b = _run(tmp_path / "b", [0.8, 0.0, 0.1, 0.7, 0.05, 0.1])  # 0.3 + 0.3 at x/c 0, 0.05 mid-chord
    out = _output(cs, monkeypatch, capsys, a, b, "--span", "0.2")
    assert "| chord 0.00-0.05 | 2 | 0.92 | 0.3000 |" in out
    assert "| chord 0.30-0.70 | 2 | 0.08 | 0.0250 |" in out
    assert "x/c 0.000, span 0.000, upper: Cp 0.5000 -> 0.8000" in out


def test_another_grid_is_refused(tmp_path, monkeypatch):
    a = _run(tmp_path / "a", [0.5, 0.0, 0.1, 0.4, 0.0, 0.1])
    b = _write(tmp_path / "b", ["x,y,z,nx,ny,nz,Cp,patch", "0,0,0,0,1,0,0.1,wing"])
    monkeypatch.setattr("sys.argv", ["x", a, b])
    with pytest.raises(SystemExit, match="not the same wall faces"):
        cs.main()


def _entropy_run(directory, faces):
    """faces: (x, ny, entropy) at one span station."""
    rows = [f"{x},0,0,0,{ny},0,0,{e},wing" for x, ny, e in faces]
    return _write(directory, ["x,y,z,nx,ny,nz,Cp,entropy,patch"] + rows)


def test_wall_entropy_averages_each_band_and_surface_across_grids(tmp_path, capsys, monkeypatch):
    coarse = _entropy_run(tmp_path / "c", [(0, 1, 0.02), (0.5, 1, 0.01), (1, 1, 0.01),
                                           (0.5, -1, 0.004)])
    fine = _entropy_run(tmp_path / "f", [(0, 1, 0.01), (0.02, 1, 0.006), (0.4, 1, 0.005),
                                         (0.6, 1, 0.003), (1, 1, 0.002), (0.5, -1, 0.002)])
    out = _output(ws, monkeypatch, capsys, coarse, fine, "--labels", "coarse,fine")
    assert "| upper | 0.00-0.05 | +2.00e-02 | +8.00e-03 |" in out
    assert "| upper | 0.30-0.70 | +1.00e-02 | +4.00e-03 |" in out
    assert "| lower | 0.30-0.70 | +4.00e-03 | +2.00e-03 |" in out
    assert "| lower | 0.00-0.05 | – | – |" in out


def test_wall_entropy_needs_the_column(tmp_path, monkeypatch):
    old = _write(tmp_path / "old", ["x,y,z,nx,ny,nz,Cp,patch", "0,0,0,0,1,0,0.1,wing"])
    monkeypatch.setattr("sys.argv", ["x", old])
    with pytest.raises(SystemExit, match="no column 'entropy'"):
        ws.main()


def test_wall_entropy_wants_one_label_per_run(tmp_path, monkeypatch):
    run = _entropy_run(tmp_path / "r", [(0, 1, 0.01), (1, 1, 0.002)])
    monkeypatch.setattr("sys.argv", ["x", run, "--labels", "a,b"])
    with pytest.raises(SystemExit, match="2 labels for 1 runs"):
        ws.main()
