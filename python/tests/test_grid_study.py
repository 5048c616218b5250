"""scripts/flutter_grid_study.py: the observed order, extrapolation and GCI of a known family."""
import importlib.util
import json
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("flutter_grid_study",
                                              ROOT / "scripts" / "flutter_grid_study.py")
gs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gs)


@pytest.mark.parametrize("p", [1.0, 2.0])
def test_order_and_limit_of_an_exact_power_law_on_unequal_ratios(p):
    cells = [30720, 103680, 245760, 829440]  # the AGARD refinements 0-3
    h = [(cells[-1] / c) ** (1 / 3) for c in cells]
    f = [0.25 + 0.04 * x ** p for x in h]
    s = gs.study(list(reversed(f)), list(reversed(cells)))  # any order
    assert s["order"] == pytest.approx(p, rel=1e-6)
    assert s["asymptotic"]
    assert s["extrapolated"] == pytest.approx(0.25, abs=1e-9)
    r = h[-2] / h[-1]
    assert s["gci_finest"] == pytest.approx(1.25 * (f[-2] - f[-1]) / f[-1] / (r ** p - 1))


def test_a_family_outside_the_asymptotic_range_gets_no_extrapolation():
    s = gs.study([0.3114, 0.2882, 0.2737], [30720, 103680, 245760])
    assert s["order"] == pytest.approx(0.365, abs=0.005)
    assert not s["asymptotic"] and "extrapolated" not in s
    s = gs.study([0.30, 0.28, 0.29], [1000, 8000, 64000])  # not monotone
    assert s["order"] is None and not s["asymptotic"]


def test_reads_rom_directories(tmp_path, capsys, monkeypatch):
    for name, cells, vf in (("a", 1000, 0.32), ("b", 8000, 0.29), ("c", 64000, 0.2825)):
        d = tmp_path / name
        (d / "M0.960" / "pulse_mode1").mkdir(parents=True)
        (d / "M0.960" / "pulse_mode1" / "summary.json").write_text(json.dumps({"cells": cells}))
        (d / "boundary.csv").write_text(
            "mach,method,vf,freq_ratio\n0.96,reduced-order,%g,0.37\n" % vf)
    out = tmp_path / "study.json"
    monkeypatch.setattr("sys.argv", ["x"] + [str(tmp_path / n) for n in "abc"] +
                        ["--json", str(out)])
    gs.main()
    s = json.loads(out.read_text())
    assert s["vf"]["order"] == pytest.approx(2.0, rel=1e-6)
    assert s["vf"]["extrapolated"] == pytest.approx(0.28, abs=1e-9)
    assert "extrapolated 0.2800" in capsys.readouterr().out


def _family(root, mach, rows):
    for name, cells, vf in rows:
        d = root / name
        (d / f"M{mach:.3f}" / "pulse_mode1").mkdir(parents=True)
        (d / f"M{mach:.3f}" / "pulse_mode1" / "summary.json").write_text(json.dumps({"cells": cells}))
        (d / "boundary.csv").write_text(
            "mach,method,vf,freq_ratio,vf_experiment,freq_ratio_experiment\n"
            f"{mach},reduced-order,{vf},0.37,0.31,0.367\n")
    return ",".join(str(root / name) for name, _, _ in rows)


def test_families_are_studied_and_plotted_together(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    a = _family(tmp_path, 0.96, (("a", 1000, 0.32), ("b", 8000, 0.29), ("c", 64000, 0.2825)))
    b = _family(tmp_path, 0.678, (("d", 1000, 0.43), ("e", 8000, 0.44), ("f", 64000, 0.43)))
    out, png = tmp_path / "study.json", tmp_path / "grid.png"
    monkeypatch.setattr("sys.argv", ["x", "--family", f"transonic@0.96={a}",
                                     "--family", f"subsonic@0.678={b}", "--line",
                                     "paper@0.96=0.26", "--plot", str(png), "--json", str(out)])
    gs.main()
    s = json.loads(out.read_text())
    assert s["transonic"]["vf"]["extrapolated"] == pytest.approx(0.28, abs=1e-9)
    assert s["subsonic"]["vf"]["order"] is None  # not monotone
    assert s["transonic"]["experiment"] == [0.31, 0.367]
    assert png.stat().st_size > 10000


def test_a_malformed_family_is_refused_by_name(monkeypatch):
    monkeypatch.setattr("sys.argv", ["x", "--family", "no-mach-given"])
    with pytest.raises(SystemExit, match="--family 'no-mach-given': expected LABEL@MACH="):
        gs.main()


def test_continuous_takes_the_models_crossing_and_names_an_unknown_label(tmp_path, monkeypatch):
    a = _family(tmp_path, 1.141, (("a", 1000, 0.90), ("b", 8000, 0.95), ("c", 64000, 0.94)))
    for name, vf in (("a", 0.32), ("b", 0.29), ("c", 0.2825)):  # the BDF2 points above differ
        (tmp_path / name / "M1.141" / "rom.json").write_text(
            json.dumps({"vf_continuous": vf, "freq_ratio_continuous": 1.4}))
    out = tmp_path / "study.json"
    monkeypatch.setattr("sys.argv", ["x", "--family", f"one@1.141={a}", "--continuous", "one",
                                     "--json", str(out)])
    gs.main()
    s = json.loads(out.read_text())["one"]
    assert s["vf"]["extrapolated"] == pytest.approx(0.28, abs=1e-9)
    assert s["method"] == "reduced-order (continuous time)"
    monkeypatch.setattr("sys.argv", ["x", "--family", f"one@1.141={a}", "--continuous", "two"])
    with pytest.raises(SystemExit, match="--continuous 'two': no --family has that label"):
        gs.main()
