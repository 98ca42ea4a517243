#!/usr/bin/env python3
"""Where and how the sheet fails at a cone or cylinder: from the break record (breaks.csv), the
breaking events (breaking.csv) and the selected peaks (peaks.csv) of finished runs.

For each run, and over the runs of an ensemble (mean and 95 % Student-t interval of the runs'
values), from analysis.start_time on (where the analysed record and its peaks start):
- broken bonds by their horizontal distance d from the structure's waterline surface at the
  moment of the break (r - D_w / 2, r from the structure's axis): at the contact (d < 2 D: the
  first rows), near (2 D to l_c / 2), at plate-bending range (l_c / 2 to 1.5 l_c) and beyond;
  and by height: in the sheet's plane, ridden up (the break point above z = D / 2), pushed down
  (below -1.5 D);
- breaking events (those with a breaking length): their count, median piece size (in particles,
  and in plan area: particles x the sheet's area per particle, from ice.length, ice.width and
  summary.json's particle count) and the fraction of long ones (breaking length at least
  l_c / 2);
- the selected peaks by what ends them: the first breaking event from 20 ms before the peak to
  0.2 s after it, and the mean peak force of peaks ended by a short piece (breaking length below
  l_c / 2), a long one, or none.
l_c is the sheet's characteristic length from analysis.json (or the ice's where the sheet has
none). A run folder must hold scenario.resolved.toml, breaks.csv and analysis.json.

usage: tools/failure_map.py RUN_OR_ENSEMBLE_DIR [RUN_OR_ENSEMBLE_DIR ...] [--out FILE.json]
                            [--diameter D]
Prints a Markdown table per folder; writes FILE.json (default: failure-map.json in the first
folder) with every number. --diameter D [m] bins the zones and heights by D instead of each run's
particle diameter, so that sheets of different D are mapped on the same edges."""
import argparse
import csv
import json
import math
import pathlib
import sys
import tomllib

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from compare_ensembles import icedem, two_digits  # noqa: E402  (beside this script)

# a peak is ended by the first breaking event in [t_peak - BEFORE, t_peak + AFTER] [s]
BEFORE, AFTER = 0.02, 0.2


def stats(values):
    """n, mean, sd and the 95 % Student-t half-width (the icedem module's statistics)."""
    m = icedem.mean_interval(values)
    out = {"n": m["n"], "mean": m["mean"], "ci95_half_width": m["half_width"]}
    if m["n"] > 1:
        out["sd"] = m["sd"]
    return out


def read_csv(path):
    if not path.exists():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def run_folders(folder):
    folder = pathlib.Path(folder)
    if (folder / "scenario.resolved.toml").exists():
        return [folder]
    return sorted(p for p in folder.glob("run-*") if (p / "analysis.json").exists())


def analyse_run(run, diameter_for_zones=None):
    sc = tomllib.loads((run / "scenario.resolved.toml").read_text())
    st = sc.get("structure", {})
    if "kind" not in st:  # [structure.NAME] tables: several structures
        sys.exit(f"{run}: the map needs a single [structure] (this run has "
                 f"{len(st)} named ones)")
    diameter = st.get("waterline_diameter", st.get("diameter"))  # a cone's, a cylinder's
    if diameter is None:
        sys.exit(f"{run}: the structure ({st['kind']}) has no waterline circle (a cone or a "
                 "cylinder has)")
    radius = 0.5 * diameter
    x0 = st["position"]
    direction = st.get("direction", [1.0, 0.0, 0.0])
    speed = st.get("velocity", 0.0)
    d = diameter_for_zones or sc["ice"]["particle_diameter"]
    water = sc.get("water", {}).get("level", 0.0)
    start = sc.get("analysis", {}).get("start_time", 0.0)  # the peaks' record starts there too
    analysis = json.loads((run / "analysis.json").read_text())
    bl = analysis.get("breaking_length", {})
    lc = bl.get("sheet_characteristic_length_m") or bl.get("ice_characteristic_length_m")
    if not lc:
        sys.exit(f"{run}: analysis.json gives no characteristic length")
    edges = [2.0 * d, 0.5 * lc, 1.5 * lc]  # (near is empty where 2 D >= l_c / 2)
    names = ["contact (< 2 D)", "near (2 D - l_c/2)", "bending (l_c/2 - 1.5 l_c)",
             "far (> 1.5 l_c)"]
    counts = [0, 0, 0, 0]
    ridden = pushed = 0
    norm = math.hypot(direction[0], direction[1], direction[2]) or 1.0
    breaks = [b for b in read_csv(run / "breaks.csv") if float(b["time_s"]) >= start]
    for b in breaks:
        t = float(b["time_s"])
        cx = x0[0] + direction[0] / norm * speed * t
        cy = x0[1] + direction[1] / norm * speed * t
        dist = math.hypot(float(b["x_m"]) - cx, float(b["y_m"]) - cy) - radius
        k = 0 if dist < edges[0] else 1 if dist < edges[1] else 2 if dist < edges[2] else 3
        counts[k] += 1
        z = float(b["z_m"]) - water
        ridden += z > 0.5 * d
        pushed += z < -1.5 * d
    n = len(breaks)
    out = {"run": str(run), "characteristic_length_m": lc, "from_time_s": start,
           "broken_bonds": n,
           "zones": names, "zone_edges_m": edges,
           "broken_bond_fraction": [c / n if n else None for c in counts],
           "ridden_up_fraction": ridden / n if n else None,
           "pushed_down_fraction": pushed / n if n else None}
    # an event whose crack has no break in front of the structure has no length (left out)
    events = [(float(e["time_s"]), int(e["piece_particles"]), float(e["breaking_length_m"]))
              for e in read_csv(run / "breaking.csv")
              if e["breaking_length_m"] and float(e["time_s"]) >= start]
    out["events"] = len(events)
    pieces = sorted(p for _, p, _ in events)
    out["median_piece_particles"] = (0.5 * (pieces[(len(pieces) - 1) // 2] +
                                            pieces[len(pieces) // 2]) if pieces else None)
    try:  # the sheet's plan area per particle (over all its layers)
        particles = json.loads((run / "summary.json").read_text())["particles"]
        per_particle = sc["ice"]["length"] * sc["ice"]["width"] / particles
    except (OSError, KeyError, ValueError, ZeroDivisionError):
        per_particle = None
    out["median_piece_area_m2"] = (out["median_piece_particles"] * per_particle
                                   if pieces and per_particle else None)
    out["long_event_fraction"] = (sum(length >= 0.5 * lc for *_, length in events) / len(events)
                                  if events else None)
    peaks = [(float(p["time_s"]), float(p["force_N"])) for p in read_csv(run / "peaks.csv")]
    ended = {"short": [], "long": [], "none": []}
    for tp, fp in peaks:
        after = [e for e in events if tp - BEFORE <= e[0] <= tp + AFTER]
        if not after:
            ended["none"].append(fp)
        else:
            ended["long" if after[0][2] >= 0.5 * lc else "short"].append(fp)
    out["peaks"] = len(peaks)
    for k, v in ended.items():
        out[f"peaks_ended_{k}"] = len(v)
        out[f"mean_peak_ended_{k}_N"] = sum(v) / len(v) if v else None
    return out


def summarize(folder, diameter_for_zones=None):
    runs = [analyse_run(r, diameter_for_zones) for r in run_folders(folder)]
    if not runs:
        sys.exit(f"{folder}: no finished run (a folder with analysis.json)")
    keys = ["broken_bonds", "ridden_up_fraction", "pushed_down_fraction", "events",
            "median_piece_particles", "median_piece_area_m2", "long_event_fraction", "peaks",
            "peaks_ended_short",
            "peaks_ended_long", "peaks_ended_none", "mean_peak_ended_short_N",
            "mean_peak_ended_long_N", "mean_peak_ended_none_N"]
    s = {k: stats([r[k] for r in runs]) for k in keys}
    for z, name in enumerate(runs[0]["zones"]):
        s[f"broken_bond_fraction {name}"] = stats([r["broken_bond_fraction"][z] for r in runs])
    return {"folder": str(folder), "runs": runs, "statistics": s}


def fmt(st):
    if st["mean"] is None:
        return "-"
    if st["ci95_half_width"] is None:
        return f"{st['mean']:.4g}"
    return f"{st['mean']:.4g} +- {two_digits(st['ci95_half_width'])}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--out")
    ap.add_argument("--diameter", type=float,
                    help="bin the zones and heights by this particle diameter [m]")
    a = ap.parse_args()
    if a.diameter is not None and not a.diameter > 0.0:
        ap.error("--diameter must be positive")
    results = [summarize(f, a.diameter) for f in a.folders]
    print("| statistic | " + " | ".join(f"{r['folder']} (n = {len(r['runs'])})"
                                        for r in results) + " |")
    print("|---" * (len(results) + 1) + "|")
    for k in results[0]["statistics"]:
        print(f"| {k} | " + " | ".join(fmt(r["statistics"][k]) for r in results) + " |")
    out = pathlib.Path(a.out) if a.out else pathlib.Path(a.folders[0]) / "failure-map.json"
    out.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
