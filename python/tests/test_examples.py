"""The examples of docs/python.md run on a small case and write what they say."""
import json
import os
import subprocess
import sys

import icedem
from conftest import SMALL, SMALL_CONE, SOURCE


def run_example(name, *args):
    return subprocess.run([sys.executable, str(SOURCE / "examples" / name), *map(str, args)],
                          capture_output=True, text=True, timeout=600, env=os.environ)


def test_plot_run(tmp_path):
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, SMALL)
    r = run_example("plot_run.py", out, "--png", tmp_path / "run.png")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cone_angle_study(tmp_path):
    out = tmp_path / "study"
    args = ["--scenario", SMALL_CONE, "--angles", "45,60", "--runs", "2", "--jobs", "2",
            "--duration", "0.3", "--set", "ice.length=1.0", "--set", "ice.width=0.6",
            "--out", out]
    r = run_example("cone_angle_study.py", *args)
    assert r.returncode == 0, r.stderr
    study = json.loads((out / "study.json").read_text())
    assert [row["cone_angle_deg"] for row in study["angles"]] == [45.0, 60.0]
    for row in study["angles"]:
        angle = row["cone_angle_deg"]
        maxima = [json.loads((out / f"angle-{angle:g}" / f"seed-{s}" / "analysis.json")
                             .read_text())["max_force_N"] for s in (1, 2)]
        assert row["max_force_N"]["n"] == 2
        assert abs(row["max_force_N"]["mean"] - sum(maxima) / 2) < 1e-9
    assert (out / "cone_angle_study.png").exists()
    # continued with the same command: the finished runs are kept
    before = (out / "angle-45" / "seed-1" / "forces.csv").stat().st_mtime_ns
    assert run_example("cone_angle_study.py", *args).returncode == 0
    assert (out / "angle-45" / "seed-1" / "forces.csv").stat().st_mtime_ns == before
