"""icedem: discrete element simulation of level ice acting on offshore structures, from Python.

The step loop is the C++ library's (icedem._core); this package reads scenarios with the command
line's validation, steps simulations whose state it shows as numpy arrays, and runs, analyses and
reports into folders exactly as ``icedem run``, ``icedem analyze`` and ``icedem report`` do. All
quantities are SI units. See docs/python.md.

    import icedem
    sc = icedem.scenario("scenarios/small-cone.toml", {"ice.packing": "random"})
    sim = icedem.Simulation(sc)
    sim.run(0.5)
    print(sim.time, sim.positions.shape, sim.structures[0]["ice_load"])
    result = icedem.run(sc, "small-cone-out", force=True)
    print(result["analysis"]["max_force_N"])
"""

from __future__ import annotations

import json
import math
import numbers
import os
import tempfile
from typing import Any, Callable, Mapping, Optional, Union

from . import _core
from ._core import InputError

__version__: str = _core.__version__
__all__ = ["InputError", "Scenario", "Simulation", "scenario", "run", "resume", "analyze",
           "report", "bending_test", "bond_strength", "calibrate_sweep", "mean_interval",
           "welch_difference", "student_t_quantile", "student_t_cdf",
           "run_statistic",
           "__version__"]

Scenario = _core.Scenario
PathLike = Union[str, "os.PathLike[str]"]
Progress = Optional[Callable[[dict], Any]]

InputError.__doc__ = """Bad input: a scenario, an override or an argument that cannot be used.

Its text is the command line's (file, line and key first); the attributes ``file``, ``line`` and
``key`` hold them (None where not known)."""


def _bad_input(key: str, what: str) -> InputError:
    """An InputError of this package's own checks, with the library's attributes."""
    err = InputError(f"key '{key}': {what}")
    err.file, err.line, err.key = None, None, key
    return err


def _is_bool(value: Any) -> bool:
    """A bool, Python's or numpy's (numpy.bool_ is not a subclass of bool)."""
    return isinstance(value, bool) or type(value).__name__ == "bool_"


def _toml_value(value: Any, key: str) -> str:
    """A Python value as a TOML value (the text of a --set override). numpy's scalars count as
    the numbers they hold (numpy.int64 as an integer, numpy.float32 as a float), numpy arrays
    as lists."""
    if _is_bool(value):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        value = float(value)
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if type(value).__name__ == "ndarray":
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, key) for v in value) + "]"
    raise _bad_input(key, f"cannot be given as {type(value).__name__} (use a number, a string, "
                          "a bool or a list of them)")


def _overrides(overrides: Optional[Mapping[str, Any]]) -> list[tuple[str, str]]:
    """{"ice.packing": "random"} as the library's (key, TOML value) overrides."""
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise _bad_input("overrides", "expected a dict of 'section.key': value")
    return [(str(k), _toml_value(v, str(k))) for k, v in overrides.items()]


def _nested(d: Mapping[str, Any]) -> dict:
    """A scenario dict with dotted keys ("ice.thickness") opened into tables."""
    out: dict = {}
    for key, value in d.items():
        parts = str(key).split(".")
        table = out
        for p in parts[:-1]:
            table = table.setdefault(p, {})
        if isinstance(value, Mapping):
            table.setdefault(parts[-1], {}).update(_nested(value))
        else:
            table[parts[-1]] = value
    return out


def _dict_to_toml(d: Mapping[str, Any], prefix: str = "") -> str:
    """A (nested) scenario dict as a TOML document: values first, then each table."""
    lines = []
    tables = []
    for key, value in d.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            tables.append((name, value))
        else:
            lines.append(f"{key} = {_toml_value(value, name)}")
    text = "\n".join(lines) + ("\n" if lines else "")
    for name, table in tables:
        text += f"\n[{name}]\n" + _dict_to_toml(table, name + ".")
    return text


def scenario(source: Union[PathLike, Mapping[str, Any], Scenario],
             overrides: Optional[Mapping[str, Any]] = None) -> Scenario:
    """A validated scenario from a TOML file or a dict, with overrides.

    ``source`` is a file name, a dict of the file's tables (``{"ice": {"thickness": 0.03}}`` or
    ``{"ice.thickness": 0.03}``), or a Scenario (returned as it is when there are no overrides).
    ``overrides`` maps keys to values as ``--set`` does: ``{"ice.packing": "random",
    "run.duration": 2.0}``; a value may also be a string with a unit (``"32 mm"``).
    Raises InputError with the command line's text (file, line and key)."""
    if isinstance(source, Scenario):
        if not overrides:
            return source
        origin = getattr(source, "_origin", None)
        if origin is not None:
            # read again from where it came from, with the overrides so far and the new ones (as
            # the command line would: derived values such as a calibrated bond strength follow)
            first, earlier = origin
            return scenario(first, {**earlier, **dict(overrides)})
        return Scenario.parse(source.toml, source.file or "<scenario>", _overrides(overrides))
    ov = _overrides(overrides)
    if isinstance(source, Mapping):
        try:
            sc = Scenario.parse(_dict_to_toml(_nested(source)), _DICT, ov)
        except InputError as err:
            raise _without_dict_line(err) from None
    else:
        sc = Scenario.load(os.fspath(source), ov)
    sc._origin = (source, dict(overrides or {}))
    return sc


_DICT = "<dict>"  # the name of the TOML text a scenario dict is written as


def _without_dict_line(err: InputError) -> InputError:
    """An error about a scenario dict without the line of the TOML text it was written as (a
    line the user never sees): "scenario dict: key 'ice.width': ..." instead of "<dict>:4: ..."."""
    text = str(err)
    if err.file != _DICT:
        return err
    prefix = _DICT + (f":{err.line}" if err.line else "") + ": "
    if text.startswith(prefix):
        text = text[len(prefix):]
    out = InputError("scenario dict: " + text)
    out.file, out.line, out.key = "scenario dict", None, err.key
    return out


def _threads(threads: Any) -> int:
    """A thread count as the command line's --threads takes it: an integer from 0 (all cores)
    to 1024 (numpy integers too); None: the scenario's (-1)."""
    if threads is None:
        return -1
    if _is_bool(threads) or not isinstance(threads, numbers.Integral):
        raise _bad_input("threads", f"must be an integer from 0 (all cores) to 1024, not "
                                    f"{threads!r}")
    if not 0 <= int(threads) <= 1024:
        raise _bad_input("threads", f"{int(threads)} is outside [0, 1024] (0: all cores)")
    return int(threads)


def _number(value: Any, key: str) -> float:
    """A finite real number (numpy's scalars too); a string, a bool, NaN or infinity is refused."""
    if _is_bool(value) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise _bad_input(key, f"must be a finite number, not {value!r}")
    return float(value)


def _run_overrides(duration: Optional[float], threads: Optional[int]) -> dict:
    extra: dict = {}
    if duration is not None:
        extra["run.duration"] = _number(duration, "duration")
    if threads is not None:
        extra["run.threads"] = _threads(threads)
    return extra


def _with(sc, overrides, duration=None, threads=None) -> Scenario:
    all_overrides = dict(overrides or {})
    all_overrides.update(_run_overrides(duration, threads))
    return scenario(sc, all_overrides)


class Simulation(_core.Simulation):
    """A simulation of an ice_structure scenario, stepped from Python (no output folder).

    Its state is read as numpy arrays that view the simulation's memory (read-only, updated as it
    steps): positions, velocities, angular_velocities [rad/s], radii, masses, bond_radii,
    bond_normal_forces [N, tension positive], bond_shear_forces [N], bond_bending_moments [N m],
    bond_strength_factors; copies: ids, broken_bonds (per particle), bond_pairs (n_bonds x 2),
    bond_intact. ``structures`` lists each structure's name, position, velocity, force, moment
    and ice load; ``energies()`` the kinetic, gravity, bond and contact energies [J]."""

    def __init__(self, source: Union[PathLike, Mapping[str, Any], Scenario],
                 overrides: Optional[Mapping[str, Any]] = None, threads: Optional[int] = None):
        super().__init__(scenario(source, overrides), _threads(threads))

    @classmethod
    def from_run(cls, dir: PathLike, threads: Optional[int] = None) -> "Simulation":
        """The simulation of a run folder at its last checkpoint (the end of a completed run):
        the model of its scenario.resolved.toml with the state of its checkpoint.bin."""
        folder = os.fspath(dir)
        for name in ("scenario.resolved.toml", "checkpoint.bin"):
            if not os.path.isfile(os.path.join(folder, name)):
                raise _bad_input("dir", f"'{folder}' holds no run to continue (no {name})")
        sim = cls(os.path.join(folder, "scenario.resolved.toml"), threads=threads)
        sim.load_checkpoint(os.path.join(folder, "checkpoint.bin"))
        return sim

    def run(self, duration: float, progress: Progress = None, every: float = 1.0) -> None:
        """Steps for ``duration`` simulated seconds (rounded to whole steps of dt).

        ``progress(dict)`` is called about every ``every`` seconds of wall-clock time and at the
        end (time, step, fraction, ice_load, broken, last). Ctrl-C stops it after the current
        step with KeyboardInterrupt; the state stays consistent and stepping may go on."""
        self.step(self.steps_for(duration), progress, every)


def run(source: Union[PathLike, Mapping[str, Any], Scenario], out: Optional[PathLike] = None,
        overrides: Optional[Mapping[str, Any]] = None, *, force: bool = False,
        duration: Optional[float] = None, threads: Optional[int] = None,
        progress: Progress = None, profile: bool = False) -> dict:
    """Runs a scenario into a folder as ``icedem run`` does (the same files for the same inputs).

    ``out`` defaults to the scenario file's name + "-out"; an existing run folder is replaced only
    with ``force``. ``progress(dict)`` gets the command's progress (time, duration, fraction, eta,
    ice_load, broken, last). Returns {"folder", "summary", "analysis"} (the JSON files as dicts;
    "bending" instead for a three-point bending test). Ctrl-C stops the run with
    KeyboardInterrupt after writing a checkpoint (continue it with ``resume``). ``profile``: time
    each stage of the step (``icedem run --profile``; summary["profile"])."""
    sc = _with(source, overrides, duration, threads)
    if out is None:
        if not sc.file or sc.file.startswith("<"):
            raise _bad_input("out", "give the output folder of a scenario that has no file name")
        out = os.path.splitext(os.path.basename(sc.file))[0] + "-out"
    return _core.run(sc, os.fspath(out), force, progress, profile)


def resume(out: PathLike, *, duration: Optional[float] = None, threads: Optional[int] = None,
           progress: Progress = None) -> dict:
    """Continues the run in ``out`` from its checkpoint (``icedem run --resume``); ``duration``
    extends it. Returns what ``run`` returns."""
    return _core.resume(os.fspath(out), _overrides(_run_overrides(duration, threads)), progress)


def analyze(dir: PathLike, overrides: Optional[Mapping[str, Any]] = None,
            reference: Optional[PathLike] = None, *, write: bool = True) -> dict:
    """Analyses a run folder's ice-load record again (``icedem analyze``), with other
    ``analysis.*`` choices or against a measured record's figures; writes analysis.json, peaks.csv,
    psd.csv, ... into it and returns analysis.json as a dict.

    ``write=False``: the load record alone (peaks, PSD, ISO loads; no breaks or breaking
    lengths), nothing written: fast, for studies of the analysis choices."""
    return _core.analyze(os.fspath(dir), _overrides(overrides),
                         None if reference is None else os.fspath(reference), write)


def mean_interval(values, level: float = 0.95) -> dict:
    """The mean of a sample with its Student-t confidence interval, as the ensembles give it:
    {"n", "missing" (None and non-finite values, left out), "mean", "sd", "level", "half_width",
    "low", "high"} (None where a sample is too small)."""
    return _core.mean_interval([math.nan if v is None else float(v) for v in values],
                               float(level))


def welch_difference(a, b, level: float = 0.95) -> dict:
    """The difference of two samples' means, b - a, with Welch's confidence interval (unequal
    variances, Welch-Satterthwaite degrees of freedom), as tools/compare_ensembles.py gives it:
    {"n_a", "n_b", "difference", "half_width", "df", "level"} (None where a side has fewer than
    two values; df None and half_width 0 without scatter). None and non-finite values are left
    out."""
    def clean(values):
        return [math.nan if v is None else float(v) for v in values]

    return _core.welch_difference(clean(a), clean(b), float(level))


student_t_quantile = _core.student_t_quantile
student_t_cdf = _core.student_t_cdf


def run_statistic(analysis: Mapping[str, Any], key: str) -> float:
    """One statistic of a run's analysis for an ensemble, as ``icedem ensemble`` reads it: NaN
    (left out of the mean) for the mean peak of a run with no peak and the median interval of a
    run with fewer than two, where analysis.json holds 0."""
    if key == "mean_peak_force_N" and analysis.get("peak_count", 0) < 1:
        return math.nan
    if key == "median_peak_interval_s" and analysis.get("peak_count", 0) < 2:
        return math.nan
    value = analysis.get(key)
    return math.nan if value is None else float(value)


def report(dir: PathLike, out: Optional[PathLike] = None, *, force: bool = False,
           python: str = "") -> str:
    """Writes the HTML report of a run or ensemble folder (``icedem report``); returns the path of
    its index.html."""
    return os.fspath(_core.report(os.fspath(dir), None if out is None else os.fspath(out), force,
                                  python))


def bending_test(source: Union[PathLike, Mapping[str, Any], Scenario],
                 overrides: Optional[Mapping[str, Any]] = None, out: Optional[PathLike] = None,
                 *, force: bool = False) -> dict:
    """Runs a three-point bending test (a scenario of kind "three_point_bending") and returns its
    bending.json as a dict (peak force, flexural strength, slopes, beam theory). Its files go to
    ``out`` when given, else to a temporary folder that is removed."""
    sc = scenario(source, overrides)
    if out is not None:
        return _core.bending_test(sc, os.fspath(out), force)
    with tempfile.TemporaryDirectory(prefix="icedem-bending-") as tmp:
        return _core.bending_test(sc, os.path.join(tmp, "test"), False)


def bond_strength(flexural_strength: float, diameter_ratio: float, *, packing: str = "square",
                  size_dispersion: float = 0.0, weibull_modulus: float = 0.0,
                  fit: Optional[PathLike] = None) -> dict:
    """The bond strength [Pa] that gives a sheet the ice's flexural strength [Pa] at D/h =
    ``diameter_ratio`` (``icedem calibrate bond-strength``): Eq. 6 with a sweep's fit.json or the
    built-in fit of the packing and scatter. Returns the command's JSON as a dict
    (bond_strength_Pa, fitted_flexural_strength_Pa, the fit)."""
    return _core.bond_strength(_number(flexural_strength, "flexural_strength"),
                               _number(diameter_ratio, "diameter_ratio"), packing,
                               _number(size_dispersion, "size_dispersion"),
                               _number(weibull_modulus, "weibull_modulus"),
                               None if fit is None else os.fspath(fit))


def _list(values: Any, key: str, item: Callable[[Any, str], Any]) -> list:
    """A sweep's list argument: None for the command's default ([] to the core), else a
    non-empty list of valid items."""
    if values is None:
        return []
    values = list(values)
    if not values:
        raise _bad_input(key, "give at least one value (None: the default)")
    return [item(v, key) for v in values]


def _seed(value: Any, key: str) -> int:
    if _is_bool(value) or not isinstance(value, numbers.Integral) or int(value) < 0:
        raise _bad_input(key, f"a seed is an integer of 0 or more, not {value!r}")
    return int(value)


def calibrate_sweep(out: PathLike, *, sizes=None, ratios=None, seeds=None,
                    overrides: Optional[Mapping[str, Any]] = None, jobs: int = 0,
                    force: bool = False) -> dict:
    """The bond-strength calibration sweep (``icedem calibrate sweep --no-plot``): bending tests
    over sizes, D/h ratios and seeds into ``out`` (None: the command's defaults; an empty list is
    refused); returns its fit.json as a dict."""
    if _is_bool(jobs) or not isinstance(jobs, numbers.Integral) or not 0 <= int(jobs) <= 1024:
        raise _bad_input("jobs", f"must be an integer from 0 (all cores) to 1024, not {jobs!r}")
    return _core.calibrate_sweep(os.fspath(out), _list(sizes, "sizes", _number),
                                 _list(ratios, "ratios", _number), _list(seeds, "seeds", _seed),
                                 _overrides(overrides), int(jobs), force)
