#!/usr/bin/env python3
"""The strength a virtual test of the sheet gives, beside its closed form.

    python3 tools/benchmark_strength.py RUN_DIR [RUN_DIR ...] [--json OUT]

RUN_DIR is the folder of an `icedem run` of one of the scenarios in scenarios/benchmarks/ (or of
one like them). The test is told from the run's structure:

- a rod and `ice.cantilever_length`: the in-situ cantilever beam; sigma_f = 6 P L / (b h^2), P the
  tip load, L from the rod's axis to the root, b the beam's width (Frederking & Timco 1983);
- a rod alone: a floating strip lifted (or pushed down) at its free edge by a line load V per
  unit width; the semi-infinite beam on an elastic foundation (Hetenyi 1946) breaks when
  V = sigma_f h^2 beta / 1.934, pi / (4 beta) from the edge, beta = (rho_w g / (4 D_p))^(1/4);
- a plane: the strip pushed onto a slope of angle a (from the plane's normal) with wall friction
  mu; the vertical edge load is V as above and the horizontal one H = xi V,
  xi = (sin a + mu cos a) / (cos a - mu sin a) (Croasdale 1980). H also compresses the strip:
  as a beam-column on the foundation, D_p w'''' + H w'' + k w = 0 (Hetenyi 1946), its largest
  moment exceeds the end load's alone (beam_column_moment); the slope's loads are also given as
  the sigma_f of that closed form (keys *_beam_column_*), with the horizontal load through the
  mid-plane (a one-layer sheet's edge spheres take the slope's push through their centres).

Each test gives the load just before the first bond broke (the last row of the record before
it, as recorded) and the peak, the largest load before the crack ran through (the load fell
below half of it) of the record smoothed by a centred 0.05 s running mean. Loads are the
record's interval means (a slope's vertical load its instantaneous force, sampled every row);
both as sigma_f equivalents (the flexural strength the closed form needs for that load), and
where the first break and the crack (the breaks of the 0.1 s after the peak) lay. D_p is
the sheet's plate rigidity from the run's summary.json (lattice theory or measured); h its
modelled thickness. Writes benchmark.json into each RUN_DIR (the values below) and prints a line.
Exit code 2 for a folder that is not a finished run of such a test.
"""

from __future__ import annotations

import argparse
import cmath
import csv
import json
import math
import sys
import tomllib
from pathlib import Path

CRACK_WINDOW_S = 0.1  # the breaks within this time after the peak load make "the crack"


SMOOTH_S = 0.05  # the loads are read off a centred running mean of this length


def smooth(t: list[float], v: list[float]) -> list[float]:
    """Centred running mean over SMOOTH_S: the quasi-static load without the ringing of single
    contacts (a test reaches its peak over seconds; a contact rings over milliseconds)."""
    if len(t) < 2:
        return list(v)
    dt = (t[-1] - t[0]) / (len(t) - 1)
    half = max(0, int(round(0.5 * SMOOTH_S / dt)))
    prefix = [0.0]
    for x in v:
        prefix.append(prefix[-1] + x)
    out = []
    for i in range(len(v)):
        a, b = max(0, i - half), min(len(v), i + half + 1)
        out.append((prefix[b] - prefix[a]) / (b - a))
    return out


DROP_FRACTION = 0.5  # the crack has run through when the load falls below this x its peak


def first_failure_peak(t: list[float], load: list[float], t_first: float) -> int:
    """The index of the largest load before the crack ran through: the running maximum at the
    first sample, after a bond broke, where the load falls below DROP_FRACTION of it (later peaks
    are the next edge's, with the broken piece on it); the record's maximum if it never falls."""
    best = 0
    for i, v in enumerate(load):
        if v > load[best]:
            best = i
        elif t[i] >= t_first and v < DROP_FRACTION * load[best] and load[best] > 0.0:
            return best
    return best


def crack_breaks(breaks: list[dict], t_peak: float) -> list[dict]:
    """The breaks that ended the peak: those from the peak's sample to CRACK_WINDOW_S after it."""
    return [b for b in breaks if t_peak - 1e-3 <= b["t"] <= t_peak + CRACK_WINDOW_S]


class BenchmarkError(Exception):
    pass


def load_record(folder: Path, name: str) -> dict[str, list[float]]:
    with open(folder / "forces.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise BenchmarkError(f"{folder / 'forces.csv'}: no rows")
    cols = {
        "t": "time_s",
        "load": f"{name}_ice_load_N",
        "mean": f"{name}_ice_load_mean_N",
        "fx": f"{name}_Fx_N",
        "fz": f"{name}_Fz_N",
    }
    for c in cols.values():
        if c not in rows[0]:
            raise BenchmarkError(f"{folder / 'forces.csv'}: no column '{c}'")
    return {k: [float(r[c]) for r in rows] for k, c in cols.items()}


def load_breaks(folder: Path) -> list[dict[str, float]]:
    with open(folder / "breaks.csv", newline="") as f:
        return [
            {"t": float(r["time_s"]), "x": float(r["x_m"]), "y": float(r["y_m"])}
            for r in csv.DictReader(f)
        ]


def beam_column_moment(v: float, n: float, m0: float, dp: float, k: float,
                       points: int = 4000) -> tuple[float, float]:
    """The largest moment per unit width [N m / m] of a semi-infinite beam of rigidity dp on a
    Winkler foundation of modulus k, loaded at its free end x = 0 by a transverse force v per unit
    width, an axial compression n and an end moment m0, and where it lies [m]:
    dp w'''' + n w'' + k w = 0 for x >= 0, with dp w''(0) = m0 and dp w'''(0) + n w'(0) = v
    (m0 counted positive where it bends the beam as v does). Below the buckling load
    n < 2 sqrt(k dp) the solution decays as exp(r x), r the two roots of dp r^4 + n r^2 + k = 0
    with a negative real part; n = 0 and m0 = 0 give Hetenyi's 0.3224 v / beta at pi / (4 beta)."""
    n_cr = 2.0 * math.sqrt(k * dp)
    if not 0.0 <= n < n_cr:
        raise BenchmarkError(f"an axial load of {n:.4g} N/m is outside 0 to the sheet's buckling "
                             f"load {n_cr:.4g} N/m: no decaying beam-column solution")
    roots = []
    for sign in (1.0, -1.0):  # r^2 = (-n +- sqrt(n^2 - 4 dp k)) / (2 dp), complex below n_cr
        r = cmath.sqrt((-n + sign * cmath.sqrt(n * n - 4.0 * dp * k)) / (2.0 * dp))
        roots.append(r if r.real < 0.0 else -r)
    r1, r2 = roots
    # dp (c1 r1^2 + c2 r2^2) = m0 and dp (c1 r1^3 + c2 r2^3) + n (c1 r1 + c2 r2) = v
    a11, a12 = dp * r1**2, dp * r2**2
    a21, a22 = dp * r1**3 + n * r1, dp * r2**3 + n * r2
    det = a11 * a22 - a12 * a21
    c1 = (m0 * a22 - a12 * v) / det
    c2 = (a11 * v - a21 * m0) / det
    beta = (k / (4.0 * dp)) ** 0.25
    best, where = -math.inf, 0.0
    for i in range(points + 1):
        x = 4.0 / beta * i / points  # the moment has decayed to 2 % by 4 / beta
        m = (dp * (c1 * r1**2 * cmath.exp(r1 * x) + c2 * r2**2 * cmath.exp(r2 * x))).real
        if m > best:
            best, where = m, x
    return best, where


def median(values: list[float]) -> float:
    v = sorted(values)
    n = len(v)
    if n == 0:
        return math.nan
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def analyse(folder: Path, cut_strip: bool = False) -> dict:
    """cut_strip: a rod test whose sheet has a cantilever cut is a floating strip cut from a
    larger sheet (ice.cantilever_length and _width its length and width), lifted at its free
    edge, not a cantilever."""
    folder = Path(folder)
    for f in ("scenario.resolved.toml", "summary.json", "forces.csv", "breaks.csv"):
        if not (folder / f).is_file():
            raise BenchmarkError(f"{folder}: no {f} (not the folder of an icedem run)")
    with open(folder / "scenario.resolved.toml", "rb") as f:
        sc = tomllib.load(f)
    summary = json.loads((folder / "summary.json").read_text())
    if summary.get("status") != "completed":
        raise BenchmarkError(f"{folder}: the run is not completed ({summary.get('status')})")
    structures = sc.get("structure", {})
    if "kind" in structures:
        structures = {structures.get("name", structures["kind"]): structures}
    if len(structures) != 1:
        raise BenchmarkError(f"{folder}: a benchmark has one structure, this run has {len(structures)}")
    name, st = next(iter(structures.items()))
    name = st.get("name", name)
    ice, water, run = sc["ice"], sc["water"], sc["run"]
    h = summary["modelled_thickness_m"]
    dp = summary.get("plate_rigidity_N_m")
    if dp is None:
        raise BenchmarkError(f"{folder}: the sheet's plate rigidity is not known (summary.json)")
    k = water["density"] * run["gravity"]
    beta = (k / (4.0 * dp)) ** 0.25
    target = sc.get("analysis", {}).get("flexural_strength")
    rec = load_record(folder, name)
    raw = {key: list(rec[key]) for key in ("mean", "fz")}
    for key in ("mean", "fx", "fz"):
        rec[key] = smooth(rec["t"], rec[key])
    breaks = load_breaks(folder)
    t_first = breaks[0]["t"] if breaks else math.nan
    # the load just before the first break: the last row before its step, unsmoothed (a window
    # about it would hold the load after the break, one before it a lower load in a fast test)
    before = [i for i, t in enumerate(rec["t"]) if t < t_first]
    i_first = before[-1] if before else None
    out: dict = {
        "folder": str(folder),
        "seed": summary["seed"],
        "icedem_version": summary["icedem_version"],
        "thickness_m": h,
        "plate_rigidity_N_m": dp,
        "beta_per_m": beta,
        "target_flexural_strength_Pa": target,
        "bond_strength_Pa": summary["bond_strength"]["tensile_strength_Pa"],
        "broken_bonds": summary["broken_bonds"],
        "first_break_time_s": t_first if breaks else None,
    }
    bond = sc["bond"]
    dist = bond.get("strength_distribution", "constant")
    out["sheet"] = {
        "packing": ice.get("packing", "square"),
        "size_dispersion": ice.get("size_dispersion", 0.0),
        "strength_distribution": dist,
        "strength_shape": bond.get("weibull_modulus", bond.get("strength_cv", 0.0))
        if dist != "constant" else 0.0,
        "diameter_ratio": ice["particle_diameter"] / ice["thickness"],
        "settings": (
            f"{ice.get('packing', 'square')} packing (size dispersion {ice.get('size_dispersion', 0.0):g}), "
            f"{dist} bond strengths"
            + (f" (modulus {bond['weibull_modulus']:g})" if dist == "weibull" else "")
            + f", bond Kn = {bond['normal_stiffness']:g} N/m, Ks = {bond['shear_stiffness']:g} N/m, "
            f"contact Kn = {sc['contact']['normal_stiffness']:g} N/m, mass model "
            f"{ice.get('mass_model', 'sphere')}, floating"
        ),
    }
    kind = st["kind"]
    cantilever = ice.get("cantilever_length", 0.0) > 0.0 and not cut_strip
    if cut_strip and not ice.get("cantilever_length", 0.0) > 0.0:
        raise BenchmarkError(f"{folder}: --cut-strip needs a sheet with ice.cantilever_length (the "
                             "strip cut from it)")
    if kind == "rod" and cantilever:
        length = ice["cantilever_length"]
        b = ice["cantilever_width"]
        arm = length - st["position"][0]
        down = st["direction"][2] < 0.0
        per = 6.0 * arm / (b * h * h)  # sigma_f per newton of tip load
        i_peak = first_failure_peak(rec["t"], rec["mean"], t_first)
        out |= {
            "test": "cantilever_down" if down else "cantilever_up",
            "beam_length_m": length,
            "beam_width_m": b,
            "lever_arm_m": arm,
            "first_break_load_N": raw["mean"][i_first] if i_first is not None else None,
            "peak_load_N": rec["mean"][i_peak],
            "peak_time_s": rec["t"][i_peak],
        }
        out["first_break_sigma_Pa"] = per * out["first_break_load_N"] if i_first is not None else None
        out["peak_sigma_Pa"] = per * out["peak_load_N"]
        crack = crack_breaks(breaks, rec["t"][i_peak])
        out["first_break_from_root_m"] = length - breaks[0]["x"] if breaks else None
        out["crack_from_root_m"] = length - median([c["x"] for c in crack]) if crack else None
        out["closed_form"] = "sigma_f = 6 P L / (b h^2); the largest moment at the root"
    elif kind in ("rod", "plane"):
        # the strip's modelled width (a lattice's rows x their pitch; a random sheet's own)
        width = ice["cantilever_width"] if cut_strip else summary.get("modelled_width_m", ice["width"])
        vb_per_sigma = h * h * beta / 1.934  # V_b / sigma_f [m]
        # the vertical edge load per unit width: the rod's ice load, or the force the ice presses
        # the slope down with (either record: smoothed for the peak, as recorded for the break)
        def vertical_of(series: dict) -> list[float]:
            if kind == "rod":
                return [abs(v) / width for v in series["mean"]]
            return [-v / width for v in series["fz"]]

        vertical, vertical_raw = vertical_of(rec), vertical_of(raw)
        if kind == "rod":
            out["test"] = "strip_edge_load_cut" if cut_strip else "strip_edge_load"
            xi = None
        else:
            n = st["normal"]
            angle = math.atan2(n[0], n[2])
            if not 5.0 <= math.degrees(angle) <= 85.0:
                raise BenchmarkError(
                    f"{folder / 'scenario.resolved.toml'}: key 'structure.normal': the slope is "
                    f"{math.degrees(angle):.3g} degrees from the horizontal; the closed form "
                    "of an upward-breaking slope is tested for 5 to 85 degrees")
            mu = sc["wall_contact"]["friction"]
            xi = (math.sin(angle) + mu * math.cos(angle)) / (math.cos(angle) - mu * math.sin(angle))
            out |= {"test": "strip_slope", "slope_angle_deg": math.degrees(angle),
                    "wall_friction": mu, "xi": xi}
            h_first = raw["mean"][i_first] / width if i_first is not None else None
            out["first_break_horizontal_N_per_m"] = h_first
            out["peak_horizontal_N_per_m"] = None  # set below, at the vertical peak
        i_peak = first_failure_peak(rec["t"], vertical, t_first)
        out["strip_width_m"] = width
        out["first_break_vertical_N_per_m"] = vertical_raw[i_first] if i_first is not None else None
        out["peak_vertical_N_per_m"] = vertical[i_peak]
        out["peak_time_s"] = rec["t"][i_peak]
        if xi is not None:
            out["peak_horizontal_N_per_m"] = rec["mean"][i_peak] / width
        if xi is not None and i_first is not None and vertical_raw[i_first] > 0.0:
            out["first_break_h_over_v"] = out["first_break_horizontal_N_per_m"] / vertical_raw[i_first]
        out["first_break_sigma_Pa"] = (
            out["first_break_vertical_N_per_m"] / vb_per_sigma if i_first is not None else None
        )
        out["peak_sigma_Pa"] = out["peak_vertical_N_per_m"] / vb_per_sigma
        if xi is not None:
            # the same loads through the beam-column closed form, the measured H compressing
            def column_sigma(v: float, hz: float) -> float:
                return 6.0 * beam_column_moment(v, hz, 0.0, dp, k)[0] / (h * h)

            out["peak_sigma_beam_column_Pa"] = column_sigma(
                out["peak_vertical_N_per_m"], out["peak_horizontal_N_per_m"])
            if h_first is not None:
                out["first_break_sigma_beam_column_Pa"] = column_sigma(
                    out["first_break_vertical_N_per_m"], h_first)
            if target:
                # the vertical load at which the moment reaches sigma_f h^2 / 6 with H = xi V
                # (the moment grows faster than V: bisection below the end load's V_b)
                lo, hi = 0.0, target * vb_per_sigma
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    lo, hi = (mid, hi) if column_sigma(mid, xi * mid) < target else (lo, mid)
                out["theory_beam_column_vertical_N_per_m"] = 0.5 * (lo + hi)
        crack = crack_breaks(breaks, out["peak_time_s"])
        out["first_break_from_edge_m"] = breaks[0]["x"] if breaks else None
        out["crack_from_edge_m"] = median([c["x"] for c in crack]) if crack else None
        out["theory_breaking_distance_m"] = math.pi / (4.0 * beta)
        if target:
            out["theory_vertical_N_per_m"] = target * vb_per_sigma
            if xi is not None:
                out["theory_horizontal_N_per_m"] = xi * target * vb_per_sigma
        out["closed_form"] = (
            "semi-infinite beam on an elastic foundation, end load V: "
            "V_b = sigma_f h^2 beta / 1.934 at pi / (4 beta) from the edge"
            + ("; H = xi V" if xi is not None else "")
        )
    else:
        raise BenchmarkError(f"{folder}: structure kind '{kind}' is not a benchmark's (rod, plane)")
    if target:
        for key in ("first_break_sigma_Pa", "peak_sigma_Pa", "first_break_sigma_beam_column_Pa",
                    "peak_sigma_beam_column_Pa"):
            if out.get(key) is not None:
                out[key.replace("_Pa", "_over_target")] = out[key] / target
    return out


def line(r: dict) -> str:
    def f(v, scale=1.0, fmt="{:.3g}"):
        return "-" if v is None else fmt.format(v * scale)

    s = (
        f"{r['folder']}: {r['test']}, seed {r['seed']}: first break at sigma_f = "
        f"{f(r.get('first_break_sigma_Pa'), 1e-3)} kPa, peak {f(r.get('peak_sigma_Pa'), 1e-3)} kPa"
    )
    if r.get("target_flexural_strength_Pa"):
        s += (
            f" ({f(r.get('first_break_sigma_over_target'), 1, '{:.2f}')} and "
            f"{f(r.get('peak_sigma_over_target'), 1, '{:.2f}')} x the target "
            f"{r['target_flexural_strength_Pa'] / 1e3:.4g} kPa)"
        )
    if "crack_from_edge_m" in r:
        s += (
            f"; crack {f(r['crack_from_edge_m'])} m from the edge (theory "
            f"{r['theory_breaking_distance_m']:.3g} m)"
        )
    if "crack_from_root_m" in r:
        s += f"; crack {f(r['crack_from_root_m'])} m from the root"
    return s


TABLE_ROWS = [
    ("first_break_sigma_over_target", "first break, sigma_f / target"),
    ("peak_sigma_over_target", "peak, sigma_f / target"),
    ("first_break_sigma_beam_column_over_target", "first break, beam-column sigma_f / target"),
    ("peak_sigma_beam_column_over_target", "peak, beam-column sigma_f / target"),
    ("first_break_sigma_Pa", "first break, sigma_f [kPa]"),
    ("peak_sigma_Pa", "peak, sigma_f [kPa]"),
    ("crack_from_edge_m", "crack from the edge [m]"),
    ("crack_from_root_m", "crack from the root [m]"),
    ("first_break_h_over_v", "H / V at the first break"),
]


def table(results: list[dict]) -> str:
    """Markdown: per test (and bond scatter), each statistic's mean +- 95 % Student-t interval."""
    import icedem  # the C++ statistics (tools/install-python.sh)

    groups: dict[str, list[dict]] = {}
    for r in results:
        groups.setdefault(r["test"], []).append(r)
    out = ["| test | n | " + " | ".join(label for _, label in TABLE_ROWS) + " |",
           "|---" * (2 + len(TABLE_ROWS)) + "|"]
    for test, rs in groups.items():
        cells = []
        for key, _ in TABLE_ROWS:
            vals = [r.get(key) for r in rs if key in r]
            if not vals:
                cells.append("-")
                continue
            scale = 1e-3 if key.endswith("_Pa") else 1.0
            m = icedem.mean_interval([None if v is None else v * scale for v in vals])
            hw = m["half_width"]
            cells.append(f"{m['mean']:.3g} +- {hw:.2g}" if hw is not None else f"{m['mean']:.3g}")
        out.append(f"| {test} | {len(rs)} | " + " | ".join(cells) + " |")
    theory = next((r for r in results if "theory_breaking_distance_m" in r), None)
    if theory:
        out.append("")
        out.append(f"Theory: breaking distance pi / (4 beta) = {theory['theory_breaking_distance_m']:.3g} m "
                   f"(D_p = {theory['plate_rigidity_N_m']:.4g} N m); the target "
                   f"{(theory['target_flexural_strength_Pa'] or 0) / 1e3:.4g} kPa.")
    return "\n".join(out) + "\n"


def cantilever_fit(results: list[dict], reference_bond_strength: float = 0.6e6) -> dict:
    """A calibration fit (the form of `icedem calibrate sweep`'s fit.json, for `ice.calibration`)
    from in-situ cantilever tests of one sheet: sigma_f / sigma_b at its peak, the tests' mean,
    at the one D / h they were made at. sigma_f is linear in the bond strength in a quasi-static
    test, so the fit gives sigma_f = c for the reference bond strength c / mean ratio."""
    tests = [r for r in results if r["test"].startswith("cantilever")]
    if not tests:
        raise BenchmarkError("a cantilever fit needs cantilever tests")
    first = tests[0]
    for r in tests:
        for key in ("packing", "size_dispersion", "strength_distribution", "strength_shape",
                    "diameter_ratio", "settings"):
            if r["sheet"][key] != first["sheet"][key]:
                raise BenchmarkError(f"{r['folder']}: another sheet ({key}) than {first['folder']}")
    ratios = [r["peak_sigma_Pa"] / r["bond_strength_Pa"] for r in tests]
    n = len(ratios)
    mean = sum(ratios) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in ratios) / (n - 1)) if n > 1 else 0.0
    c = reference_bond_strength * mean
    residuals = [reference_bond_strength * x - c for x in ratios]
    sh = first["sheet"]
    return {
        "form": "sigma_f = a exp(-D_bar / b) + c, D_bar = particle diameter / specimen thickness",
        "a_Pa": 0.0,
        "b": 1.0,
        "c_Pa": c,
        "reference_bond_strength_Pa": reference_bond_strength,
        "min_diameter_ratio": sh["diameter_ratio"],
        "max_diameter_ratio": sh["diameter_ratio"],
        "points": n,
        "rms_residual_Pa": math.sqrt(sum(x * x for x in residuals) / n),
        "max_residual_Pa": max(abs(x) for x in residuals),
        "spread_Pa": reference_bond_strength * sd,
        "seeds": n,
        "packing": sh["packing"],
        "size_dispersion": sh["size_dispersion"],
        "strength_distribution": sh["strength_distribution"],
        "strength_shape": sh["strength_shape"],
        "settings": sh["settings"] + f"; in-situ cantilever beams, the peak of each ({first['test']}, "
                    f"L = {first['beam_length_m']:.4g} m, b = {first['beam_width_m']:.4g} m, "
                    "tools/benchmark_strength.py --fit)",
        "test": "in-situ cantilever",
        "tests": [{"seed": r["seed"], "sigma_f_over_sigma_b": x} for r, x in zip(tests, ratios)],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folders", nargs="+", type=Path)
    ap.add_argument("--cut-strip", action="store_true",
                    help="the rod tests' sheets with a cantilever cut are strips cut from a larger "
                         "sheet, lifted at their free edge (the strip's closed form)")
    ap.add_argument("--json", type=Path, help="also write every result into this file (a list)")
    ap.add_argument("--fit", type=Path,
                    help="also write a calibration fit (fit.json, for ice.calibration) from the "
                         "cantilever tests among the folders")
    ap.add_argument("--table", type=Path,
                    help="also write a markdown table of each test's means and 95 %% intervals")
    args = ap.parse_args(argv)
    results = []
    try:
        for folder in args.folders:
            r = analyse(folder, cut_strip=args.cut_strip)
            (folder / "benchmark.json").write_text(json.dumps(r, indent=2) + "\n")
            print(line(r))
            results.append(r)
    except (BenchmarkError, KeyError, tomllib.TOMLDecodeError) as e:
        print(f"benchmark_strength: error: {e}", file=sys.stderr)
        return 2
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    if args.fit:
        try:
            fit = cantilever_fit(results)
        except BenchmarkError as e:
            print(f"benchmark_strength: error: {e}", file=sys.stderr)
            return 2
        args.fit.write_text(json.dumps(fit, indent=2) + "\n")
        print(f"fit: sigma_f = {fit['c_Pa']:.6g} Pa for bond strength "
              f"{fit['reference_bond_strength_Pa']:.6g} Pa ({fit['points']} tests)")
    if args.table:
        t = table(results)
        args.table.write_text(t)
        print(t, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
