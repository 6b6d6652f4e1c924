"""The example script reproduces Table III and writes Fig. 11."""

import runpy
import sys

from conftest import REPO


def test_table3_example_writes_fig11_and_prints_table_iii(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["table3.py", str(tmp_path)])
    runpy.run_path(str(REPO / "python" / "examples" / "table3.py"), run_name="__main__")
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| ") and "/" in line]
    rows = [r for r in rows if "paper" not in r]
    assert len(rows) == 10  # Table III's ten fingers
    pairs = [cell.split(" / ") for r in rows for cell in r.strip("| ").split(" | ")[2:]]
    assert len(pairs) == 30
    for paper, computed in pairs:
        # As test_table3: a dash where the paper prints one, else within 0.5 mm of it.
        if paper == "-":
            assert computed == "-"
        else:
            assert abs(float(computed) - float(paper)) <= 0.5
    assert "| 140 | 0.30 | 140.2 / " in out  # the paper's column, as printed in Table III
    png, svg = tmp_path / "fig11.png", tmp_path / "fig11.svg"
    assert png.read_bytes().startswith(b"\x89PNG") and png.stat().st_size > 10_000
    assert b"<svg" in svg.read_bytes()[:500]
