import csv
import io
import json
import subprocess
import sys

from rollslip_analytic.cli.main import main


def test_simulate_summary(capsys):
    assert main(["simulate", "--omega", "0.815", "--mu-s", "0.004", "--periods", "20"]) == 0
    out = capsys.readouterr().out
    assert "segments" in out and "slip-" in out and "final state" in out and "wall time" in out


def test_simulate_json_and_csv(tmp_path):
    j, c = tmp_path / "s.json", tmp_path / "s.csv"
    assert main(["simulate", "--periods", "30", "--mu-s", "0.004", "--json", str(j), "--csv", str(c)]) == 0
    doc = json.loads(j.read_text())
    rows = list(csv.DictReader(io.StringIO(c.read_text())))
    assert len(rows) == len(doc["segments"]) > 1
    assert float(rows[1]["t_start"]) == doc["segments"][1]["t_start"]   # repr round-trips


def test_bad_parameter_exits_2(capsys):
    assert main(["simulate", "--m", "-1"]) == 2
    assert "m must be > 0" in capsys.readouterr().err


def test_python_dash_m_entry_point():
    r = subprocess.run([sys.executable, "-m", "rollslip_analytic", "simulate", "--t-end", "50",
                        "--json", "-"], capture_output=True, text=True, check=True)
    assert json.loads(r.stdout)["t_end"] == 50.0
