"""A simulation stepped from Python: its state as numpy arrays (shapes, units, dtypes, views),
the loads, the energies, progress and Ctrl-C."""
import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import icedem
from conftest import SMALL, SMALL_CONE, cli, set_args

D = 0.03203  # small-cone.toml's particle diameter [m]


@pytest.fixture(scope="module")
def sim():
    return icedem.Simulation(SMALL_CONE, SMALL)


def test_particle_arrays(sim):
    n = sim.particle_count
    # a square sheet of one layer: 1 m / D columns x 0.6 m / D rows
    assert n == math.floor(1.0 / D) * math.floor(0.6 / D)
    for name in ("positions", "velocities", "angular_velocities"):
        a = getattr(sim, name)
        assert a.shape == (n, 3) and a.dtype == np.float64, name
        assert not a.flags.writeable, name
    np.testing.assert_allclose(sim.radii, D / 2, rtol=1e-12)
    # the sphere mass model: rho_i pi D^3 / 6 [kg]
    np.testing.assert_allclose(sim.masses, 920.0 * math.pi * D**3 / 6, rtol=1e-12)
    assert sim.ids.dtype == np.uint32 and sorted(sim.ids) == list(range(n))
    # centres at the water line level: within a radius of z = 0 (floating equilibrium)
    assert np.all(np.abs(sim.positions[:, 2]) < D)


def test_bond_arrays(sim):
    nb = sim.bond_count
    pairs = sim.bond_pairs
    assert pairs.shape == (nb, 2) and pairs.dtype == np.uint32
    assert np.all(pairs[:, 0] < pairs[:, 1])
    # square lattice, one layer: (cols - 1) rows + cols (rows - 1) bonds
    cols, rows = math.floor(1.0 / D), math.floor(0.6 / D)
    assert nb == (cols - 1) * rows + cols * (rows - 1)
    assert sim.bond_intact.dtype == np.bool_
    for name, shape in (("bond_radii", (nb,)), ("bond_normal_forces", (nb,)),
                        ("bond_shear_forces", (nb, 3)), ("bond_bending_moments", (nb, 3)),
                        ("bond_strength_factors", (nb,))):
        a = getattr(sim, name)
        assert a.shape == shape and a.dtype == np.float64, name
    np.testing.assert_allclose(sim.bond_strength_factors, 1.0)  # identical bonds


def test_views_follow_the_simulation_and_counts_add_up():
    s = icedem.Simulation(SMALL_CONE, SMALL)
    x = s.positions
    before = x.copy()
    assert s.time == 0.0
    s.run(0.3)
    assert s.step_count == round(0.3 / s.dt)
    assert s.time == pytest.approx(s.step_count * s.dt, rel=1e-12)
    # the view shows the moved sheet without being fetched again
    assert not np.array_equal(x, before)
    np.testing.assert_array_equal(x, s.positions)
    broken = int(np.count_nonzero(~s.bond_intact))
    assert broken > 0
    assert int(s.broken_bonds.sum()) == 2 * broken
    e = s.energies()
    assert set(e) == {"kinetic", "gravity", "bond", "contact", "total"}
    assert e["total"] == pytest.approx(e["kinetic"] + e["gravity"] + e["bond"] + e["contact"])
    (cone,) = s.structures
    assert cone["name"] == "cone" and len(cone["force"]) == 3
    assert cone["ice_load"] == pytest.approx(-cone["force"][0])  # drive along +x: load = -Fx
    assert cone["ice_load"] == s.ice_load(0)


def test_state_equals_the_command_lines_run(tmp_path):
    """The same scenario stepped from Python and run by `icedem run` ends in the same state: the
    last load of forces.csv and the number of breaks."""
    s = icedem.Simulation(SMALL_CONE, SMALL)
    s.run(0.3)
    out = tmp_path / "cli"
    cli("run", SMALL_CONE, *set_args(SMALL), "--out", out, "--quiet")
    last = (out / "forces.csv").read_text().strip().splitlines()[-1].split(",")
    assert float(last[0]) == pytest.approx(s.time, abs=1e-6)
    assert float(last[1]) == pytest.approx(s.ice_load(0), rel=1e-6)
    breaks = (out / "breaks.csv").read_text().strip().splitlines()
    assert len(breaks) - 1 == int(np.count_nonzero(~s.bond_intact))


def test_same_state_for_any_thread_count():
    one = icedem.Simulation(SMALL_CONE, SMALL, threads=1)
    two = icedem.Simulation(SMALL_CONE, SMALL, threads=2)
    one.step(300)
    two.step(300)
    assert one.state_hash() == two.state_hash()


def test_progress_and_its_errors():
    s = icedem.Simulation(SMALL_CONE, SMALL)
    seen = []
    s.run(0.01, progress=seen.append, every=0.0)
    assert seen and seen[-1]["last"] and seen[-1]["fraction"] == pytest.approx(1.0)
    assert {"time", "step", "fraction", "ice_load", "broken", "last"} <= set(seen[-1])

    def fail(_):
        raise RuntimeError("stop here")

    step = s.step_count
    with pytest.raises(RuntimeError, match="stop here"):
        s.run(0.01, progress=fail, every=0.0)
    assert s.step_count == step + 1  # stopped after the step whose report failed
    with pytest.raises(icedem.InputError) as info:
        s.run(-1.0)
    assert info.value.key == "duration"


def test_ctrl_c_stops_stepping_with_keyboard_interrupt():
    script = textwrap.dedent(f"""
        import os, signal, threading, icedem
        sim = icedem.Simulation({str(SMALL_CONE)!r}, {{"ice.length": 3.0, "ice.width": 2.0}})
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            sim.run(100.0)
        except KeyboardInterrupt:
            n = sim.step_count
            sim.step(2)  # the state stays usable
            print("interrupted", n, sim.step_count == n + 2, n < sim.steps_for(100.0))
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=120, env=os.environ)
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    assert words[0] == "interrupted" and int(words[1]) > 0 and words[2:] == ["True", "True"]


def test_a_bending_scenario_is_not_a_simulation():
    with pytest.raises(icedem.InputError) as info:
        icedem.Simulation(SMALL_CONE.parent / "three-point-bending.toml")
    assert info.value.key == "kind"


def test_threads_are_checked_as_the_command_line_checks_them():
    sc = icedem.scenario(SMALL_CONE, {"ice.length": 0.5, "ice.width": 0.3})
    for bad in (5000, -2, 1025, "2", 2.7, True):
        with pytest.raises(icedem.InputError) as info:
            icedem.Simulation(sc, threads=bad)
        assert info.value.key == "threads", bad
    # the compiled class checks the range itself
    with pytest.raises(icedem.InputError) as info:
        icedem._core.Simulation(sc, 5000)
    assert "5000 is outside [0, 1024]" in str(info.value)
    assert icedem.Simulation(sc, threads=np.int64(1)).particle_count > 0
