"""Runs into folders as the command line makes them, their analysis, report and resume, Ctrl-C
with a checkpoint, and the bending calibration."""
import json
import math
import os
import subprocess
import sys
import textwrap

import pytest

import icedem
from conftest import SMALL, SMALL_CONE, SOURCE, cli, set_args

# the files of a run folder that hold no wall-clock time and no path of the folder
SAME_FILES = ["scenario.resolved.toml", "forces.csv", "breaks.csv", "peaks.csv", "psd.csv",
              "load.csv", "breaking.csv", "snapshots.pvd"]


def test_run_writes_the_command_lines_files(tmp_path):
    py_out, cli_out = tmp_path / "py", tmp_path / "cli"
    result = icedem.run(SMALL_CONE, py_out, SMALL)
    cli("run", SMALL_CONE, *set_args(SMALL), "--out", cli_out, "--quiet")
    for name in SAME_FILES:
        assert (py_out / name).read_bytes() == (cli_out / name).read_bytes(), name
    snaps = sorted(p.name for p in (cli_out / "snapshots").iterdir())
    assert snaps == sorted(p.name for p in (py_out / "snapshots").iterdir())
    for name in snaps:
        assert (py_out / "snapshots" / name).read_bytes() == \
            (cli_out / "snapshots" / name).read_bytes(), name
    assert result["folder"] == py_out
    assert result["summary"]["status"] == "completed"
    assert result["analysis"] == json.loads((py_out / "analysis.json").read_text())


def test_simulation_of_a_finished_run(tmp_path):
    """A run folder opened as a Simulation holds the run's final state."""
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, SMALL)
    sim = icedem.Simulation.from_run(out)
    stepped = icedem.Simulation(SMALL_CONE, SMALL)
    stepped.run(0.3)
    assert sim.time == stepped.time and sim.step_count == stepped.step_count
    assert sim.state_hash() == stepped.state_hash()
    breaks = (out / "breaks.csv").read_text().strip().splitlines()
    assert int(sim.broken_bonds.sum()) == 2 * (len(breaks) - 1)
    with pytest.raises(icedem.InputError):
        icedem.Simulation.from_run(tmp_path / "nothing")


def test_run_with_profile(tmp_path):
    r = icedem.run(SMALL_CONE, tmp_path / "run", SMALL, profile=True)
    p = r["summary"]["profile"]
    assert p["steps"] == r["summary"]["steps"]
    assert set(p["stages"]) == {"integration", "neighbors", "bonds", "contacts", "gather",
                                "structures", "water", "output"}
    # the timed stages lie within the run's wall-clock time
    assert 0 < p["seconds"] <= r["summary"]["wall_time_s"]


def test_run_keeps_an_existing_folder_without_force(tmp_path):
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, SMALL)
    forces = (out / "forces.csv").read_bytes()
    with pytest.raises(icedem.InputError) as info:
        icedem.run(SMALL_CONE, out, SMALL)
    assert "--force" in str(info.value)
    assert (out / "forces.csv").read_bytes() == forces
    icedem.run(SMALL_CONE, out, SMALL, force=True)
    assert (out / "forces.csv").read_bytes() == forces


def test_ctrl_c_leaves_a_checkpoint_to_resume(tmp_path):
    """Interrupted by SIGINT half-way, the run raises KeyboardInterrupt with its checkpoint written;
    resumed, it ends with the records of an uninterrupted run."""
    settings = dict(SMALL, **{"run.duration": 3.0})
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    icedem.run(SMALL_CONE, whole, settings)
    # the signal comes from another thread while the run steps (no Python code runs in between)
    script = textwrap.dedent(f"""
        import os, signal, threading, icedem
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            icedem.run({str(SMALL_CONE)!r}, {str(cut)!r}, {settings!r})
        except KeyboardInterrupt:
            print("interrupted")
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=300, env=os.environ)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["interrupted"]
    assert (cut / "checkpoint.bin").exists()
    assert json.loads((cut / "summary.json").read_text())["status"] == "interrupted"
    resumed = icedem.resume(cut)
    assert resumed["summary"]["status"] == "completed"
    for name in ("forces.csv", "breaks.csv"):
        assert (cut / name).read_bytes() == (whole / name).read_bytes(), name


def test_analyze_with_other_choices(tmp_path):
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, SMALL)
    default = icedem.analyze(out)
    assert default["choices"]["floor_fraction"] == pytest.approx(0.2)
    stricter = icedem.analyze(out, {"analysis.floor_fraction": 0.6})
    assert stricter["choices"]["floor_fraction"] == pytest.approx(0.6)
    assert stricter["peak_count"] <= default["peak_count"]
    # as `icedem analyze` writes it
    cli("analyze", out, "--set", "analysis.floor_fraction=0.6")
    assert json.loads((out / "analysis.json").read_text()) == stricter
    # in memory: the same record's figures, no breaks, nothing written
    written = (out / "analysis.json").read_bytes()
    quick = icedem.analyze(out, {"analysis.floor_fraction": 0.6}, write=False)
    assert (out / "analysis.json").read_bytes() == written
    for key in ("max_force_N", "mean_peak_force_N", "peak_count", "median_peak_interval_s",
                "dominant_frequency_Hz", "choices"):
        assert quick[key] == stricter[key], key
    assert "failure" not in quick and "breaking_length" not in quick
    with pytest.raises(icedem.InputError) as info:
        icedem.analyze(out, {"ice.thickness": 0.04})
    assert info.value.key == "ice.thickness"
    with pytest.raises(icedem.InputError) as info:
        icedem.analyze(tmp_path / "nothing")
    assert info.value.key == "dir"


def test_report(tmp_path):
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, SMALL)
    index = icedem.report(out)
    assert index == os.fspath(out / "report" / "index.html")
    assert "<html" in (out / "report" / "index.html").read_text().lower()


def test_run_statistic_leaves_out_what_too_few_peaks_do_not_have():
    none = {"peak_count": 0, "mean_peak_force_N": 0.0, "median_peak_interval_s": 0.0,
            "max_force_N": 12.5}
    assert math.isnan(icedem.run_statistic(none, "mean_peak_force_N"))
    assert math.isnan(icedem.run_statistic(none, "median_peak_interval_s"))
    assert icedem.run_statistic(none, "max_force_N") == 12.5
    assert icedem.run_statistic(none, "peak_count") == 0.0
    one = dict(none, peak_count=1, mean_peak_force_N=40.0)
    assert icedem.run_statistic(one, "mean_peak_force_N") == 40.0
    assert math.isnan(icedem.run_statistic(one, "median_peak_interval_s"))


def test_bond_strength_equals_the_command():
    py = icedem.bond_strength(60.6e3, 1.0)
    r = cli("calibrate", "bond-strength", "--flexural-strength", "60.6 kPa",
            "--diameter-ratio", "1")
    assert py == json.loads(r.stdout)
    rnd = icedem.bond_strength(60.6e3, 1.0, packing="random", size_dispersion=0.2,
                               weibull_modulus=5)
    assert rnd["bond_strength_Pa"] == pytest.approx(
        60.6e3 * rnd["fit"]["reference_bond_strength_Pa"] / rnd["fitted_flexural_strength_Pa"])
    with pytest.raises(icedem.InputError) as info:
        icedem.bond_strength(60.6e3, 50.0)
    assert info.value.key == "diameter_ratio"
    with pytest.raises(icedem.InputError) as info:
        icedem.bond_strength(60.6e3, 1.0, packing="random")
    assert info.value.key == "packing"


def test_bending_test_gives_the_beams_strength(tmp_path):
    beam = {"ice.width": 0.05, "ice.thickness": 0.05, "ice.particle_diameter": 0.025,
            "bending.span": 0.25}
    r = icedem.bending_test(SOURCE / "scenarios" / "three-point-bending.toml", beam)
    assert r["failed"] is True
    assert r["flexural_strength_Pa"] > 0
    out = tmp_path / "beam"
    same = icedem.bending_test(SOURCE / "scenarios" / "three-point-bending.toml", beam, out)
    assert (out / "bending.json").exists()
    assert same["flexural_strength_Pa"] == r["flexural_strength_Pa"]
    with pytest.raises(icedem.InputError):
        icedem.bending_test(SMALL_CONE)


def test_bond_strength_checks_its_inputs_as_the_command_does():
    for args, key in (((-1, 1.0), "flexural_strength"), ((0.0, 1.0), "flexural_strength"),
                      ((math.nan, 1.0), "flexural_strength"), ((math.inf, 1.0), "flexural_strength"),
                      ((60.6e3, math.nan), "diameter_ratio")):
        with pytest.raises(icedem.InputError) as info:
            icedem.bond_strength(*args)
        assert info.value.key == key, args
    with pytest.raises(icedem.InputError) as info:
        icedem.bond_strength(60.6e3, 1.0, weibull_modulus=-1)
    assert info.value.key == "weibull_modulus"
    with pytest.raises(icedem.InputError) as info:
        icedem.bond_strength(60.6e3, 1.0, size_dispersion=0.9)
    assert info.value.key == "size_dispersion"
    r = cli("calibrate", "bond-strength", "--flexural-strength=-1 kPa", "--diameter-ratio", "1",
            check=False)
    assert r.returncode == 2 and "option '--flexural-strength'" in r.stderr


def test_calibrate_sweep_refuses_empty_lists_and_bad_seeds(tmp_path):
    for kwargs, key in (({"sizes": []}, "sizes"), ({"ratios": []}, "ratios"),
                        ({"seeds": []}, "seeds"), ({"seeds": [1.5]}, "seeds"),
                        ({"sizes": [math.nan]}, "sizes"), ({"jobs": 5000}, "jobs")):
        with pytest.raises(icedem.InputError) as info:
            icedem.calibrate_sweep(tmp_path / "sweep", **kwargs)
        assert info.value.key == key, kwargs
    assert not (tmp_path / "sweep").exists()


def test_from_run_without_a_checkpoint_is_bad_input(tmp_path):
    with pytest.raises(icedem.InputError) as info:
        icedem.Simulation.from_run(tmp_path)
    assert "holds no run" in str(info.value)
    # a damaged checkpoint too (the command line's exit 2)
    out = tmp_path / "run"
    icedem.run(SMALL_CONE, out, dict(SMALL, **{"run.duration": 0.01}))
    (out / "checkpoint.bin").write_bytes(b"not a checkpoint")
    with pytest.raises(icedem.InputError) as info:
        icedem.Simulation.from_run(out)
    assert "checkpoint.bin" in str(info.value)
