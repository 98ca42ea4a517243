"""Shared set-up of the module's tests: the command-line program beside the module (ICEDEM_EXE),
the repository (ICEDEM_SOURCE_DIR), and a small, fast cone scenario."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("ICEDEM_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
EXE = os.environ.get("ICEDEM_EXE", "icedem")
SMALL_CONE = SOURCE / "scenarios" / "small-cone.toml"
# a 1 m x 0.6 m sheet that reaches the cone, breaks 28 bonds and carries about 60 N within 0.3 s
SMALL = {"ice.length": 1.0, "ice.width": 0.6, "run.duration": 0.3, "run.threads": 1,
         "output.snapshot_interval": 0.1, "output.checkpoint_interval": 0.1}


def set_args(overrides):
    """The command line's --set options for an overrides dict (numbers as they are)."""
    out = []
    for k, v in overrides.items():
        out += ["--set", f"{k}={v}"]
    return out


def cli(*args, check=True):
    """Runs the command-line program; returns the completed process (text output)."""
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, check=check)


@pytest.fixture
def small_cone():
    return SMALL_CONE, dict(SMALL)
