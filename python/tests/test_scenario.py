"""Scenarios from Python: the command line's validation, values and error text."""
import tomllib

import pytest

import icedem
from conftest import SMALL_CONE, cli, set_args


def without_provenance(toml_text):
    data = tomllib.loads(toml_text)
    data.pop("provenance", None)
    return data


def test_version_is_the_programs():
    assert cli("--version").stdout.split()[-1] == icedem.__version__


def test_file_with_overrides_resolves_as_check_does():
    sc = icedem.scenario(SMALL_CONE, {"ice.packing": "hexagonal", "structure.velocity": 0.1})
    assert sc.kind == "ice_structure"
    assert sc.file == str(SMALL_CONE)
    data = tomllib.loads(sc.toml)
    assert data["ice"]["packing"] == "hexagonal"
    assert data["structure"]["velocity"] == pytest.approx(0.1)
    # `icedem check` prints the same resolved scenario (its comment lines aside)
    out = cli("check", SMALL_CONE, "--set", "ice.packing=hexagonal", "--set",
              "structure.velocity=0.1").stdout
    checked = "\n".join(line for line in out.splitlines() if not line.startswith("#"))
    assert without_provenance(checked) == without_provenance(sc.toml)


def test_dict_scenario_equals_its_file():
    with open(SMALL_CONE, "rb") as f:
        tables = tomllib.load(f)
    from_dict = icedem.scenario(tables)
    from_file = icedem.scenario(SMALL_CONE)
    assert without_provenance(from_dict.toml) == without_provenance(from_file.toml)
    # dotted keys and units as strings
    dotted = dict(tables)
    dotted.pop("ice")
    dotted.update({f"ice.{k}": v for k, v in tables["ice"].items()})
    dotted["ice.thickness"] = "40 mm"
    assert tomllib.loads(icedem.scenario(dotted).toml)["ice"]["thickness"] == pytest.approx(0.04)


def test_scenario_with_overrides_of_a_scenario():
    base = icedem.scenario(SMALL_CONE)
    assert icedem.scenario(base) is base
    changed = icedem.scenario(base, {"run.seed": 7})
    assert changed.seed == 7 and base.seed == 1


def test_overrides_of_a_scenario_are_read_as_the_command_line_reads_them():
    """A bond strength derived from ice.flexural_strength follows a changed flexural strength, as
    with --set on the file (the resolved text holds only the derived strength)."""
    hsva = SMALL_CONE.parent / "hsva-1010.toml"
    base = icedem.scenario(hsva, {"run.seed": 3})
    changed = icedem.scenario(base, {"ice.flexural_strength": "30.3 kPa"})
    direct = icedem.scenario(hsva, {"run.seed": 3, "ice.flexural_strength": "30.3 kPa"})
    assert changed.toml == direct.toml and changed.seed == 3
    strength = (lambda sc: tomllib.loads(sc.toml)["bond"]["tensile_strength"])
    assert strength(changed) == pytest.approx(strength(base) / 2, rel=1e-12)


def test_bad_override_raises_with_the_key_and_the_commands_text():
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario(SMALL_CONE, {"ice.packing": "bogus"})
    err = info.value
    assert isinstance(err, ValueError)
    assert err.key == "ice.packing" and err.line is None
    # the command line says the same for the same --set
    r = cli("check", SMALL_CONE, *set_args({"ice.packing": '"bogus"'}), check=False)
    assert r.returncode == 2
    assert r.stderr.strip() == f"icedem: error: {err}"


def test_unknown_key_and_bad_type_name_the_key():
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario(SMALL_CONE, {"ice.thicknes": 0.03})
    assert info.value.key == "ice.thicknes"
    assert "unknown key" in str(info.value)
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario(SMALL_CONE, {"ice.thickness": object()})
    assert info.value.key == "ice.thickness"


def test_bad_file_names_file_line_and_key(tmp_path):
    lines = SMALL_CONE.read_text().splitlines()
    line = next(k for k, text in enumerate(lines) if text.startswith("thickness ="))
    lines[line] = 'thickness = "32 parsecs"'
    bad = tmp_path / "bad.toml"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario(bad)
    err = info.value
    assert (err.file, err.line, err.key) == (str(bad), line + 1, "ice.thickness")
    r = cli("check", bad, check=False)
    assert r.returncode == 2 and r.stderr.strip() == f"icedem: error: {err}"


def test_missing_file():
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario("no-such-scenario.toml")
    assert "no-such-scenario.toml" in str(info.value)


def test_numpy_scalars_are_the_numbers_they_hold():
    np = pytest.importorskip("numpy")
    sc = icedem.scenario(SMALL_CONE, {"ice.width": np.float32(0.5), "run.seed": np.int64(7),
                                      "ice.length": np.float64(0.75)})
    data = tomllib.loads(sc.toml)
    assert data["ice"]["width"] == pytest.approx(0.5)
    assert data["ice"]["length"] == 0.75
    assert data["run"]["seed"] == 7
    # in a dict scenario too, and a numpy array as a list
    with open(SMALL_CONE, "rb") as f:
        tables = tomllib.load(f)
    tables["ice"]["width"] = np.float32(0.5)
    data = tomllib.loads(icedem.scenario(tables).toml)
    assert data["ice"]["width"] == pytest.approx(0.5)
    position = tomllib.loads(icedem.scenario(SMALL_CONE).toml)["structure"]["position"]
    moved = np.array(position) + np.array([0.0, 0.05, 0.0])
    data = tomllib.loads(icedem.scenario(SMALL_CONE, {"structure.position": moved}).toml)
    assert data["structure"]["position"] == pytest.approx(moved.tolist())


def test_errors_of_a_dict_scenario_cite_no_line_of_its_toml_text():
    with open(SMALL_CONE, "rb") as f:
        tables = tomllib.load(f)
    tables["ice"]["width"] = -0.4
    with pytest.raises(icedem.InputError) as info:
        icedem.scenario(tables)
    err = info.value
    assert str(err).startswith("scenario dict: key 'ice.width': must be positive"), str(err)
    assert "<dict>" not in str(err)
    assert (err.file, err.line, err.key) == ("scenario dict", None, "ice.width")


def test_non_finite_values_are_refused_by_key():
    for value in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(icedem.InputError) as info:
            icedem.scenario(SMALL_CONE, {"structure.velocity": value})
        assert info.value.key == "structure.velocity"
        assert "not finite" in str(info.value)
