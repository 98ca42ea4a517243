#!/usr/bin/env python3
"""Isotropy of a sheet in bending: three-point bending tests of beams cut from a sheet of one
layer (or --layers N of D = h / N) along x (0 degrees), at 45 degrees and along y (90 degrees),
several seeds each, loaded through
their particles (bending.kinematic). Prints, per packing and orientation, the mean and the 95 %
Student-t interval of the bending rigidity per unit width EI/b = slope S^3 / (48 b) and of the
flexural strength, and the ratios of the orientations' means; writes isotropy.json.

usage: tools/isotropy.py ICEDEM OUT_DIR [--seeds N] [--jobs J] [--packings random,square]
                         [--layers N]
(packings: random (size dispersion 0.2), random_s0 (equal spheres), square, hexagonal)
Exit 1 when a random packing's orientations differ by more than 10 % in either mean (the
criterion of docs/models.md), 0 otherwise."""
import argparse
import concurrent.futures
import json
import math
import os
import pathlib
import subprocess
import sys

# the beam: h = 32.03 mm (the HSVA sheet), span 20 h, width 12 h, N layers of D = h / N; the
# supports and the platen are h in diameter for every N (as the calibration's beams)
H = 0.03203


def scenario(layers):
    d = H / layers
    return f"""kind = "three_point_bending"
[ice]
width = {12 * H}
thickness = {H}
particle_diameter = {d}
[bending]
span = {20 * H}
support_diameter = {H}
platen_diameter = {H}
cut = true
kinematic = true
[bond]
strength = "0.6 MPa"
[wall_contact]
friction = 0.0
"""

PACKINGS = {"random": ["--set", "ice.packing=random", "--set", "ice.size_dispersion=0.2"],
            "random_s0": ["--set", "ice.packing=random", "--set", "ice.size_dispersion=0"],
            "square": ["--set", "ice.packing=square"],
            "hexagonal": ["--set", "ice.packing=hexagonal"]}
ANGLES = [0.0, 45.0, 90.0]
def stats(values):
    """n, mean, sd (0 for one value) and the 95 % Student-t half-width (the icedem module's)."""
    import icedem  # tools/install-python.sh

    m = icedem.mean_interval(values)
    half = m["half_width"] if m["half_width"] is not None else float("nan")
    return {"n": m["n"], "mean": m["mean"], "sd": m["sd"] if m["sd"] is not None else 0.0,
            "ci95_half_width": half}


def run_one(icedem, out, packing, angle, seed):
    folder = out / f"{packing}_a{angle:g}_s{seed}"
    cmd = [icedem, "run", str(out / "beam.toml"), "--out", str(folder), "--force", "--quiet",
           "--set", f"bending.orientation_deg={angle}", "--set", f"run.seed={seed}",
           "--set", "run.threads=1"] + PACKINGS[packing]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    r = json.loads((folder / "bending.json").read_text())
    return packing, angle, seed, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("icedem")
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--packings", default="random,square")
    ap.add_argument("--layers", type=int, default=1, help="layers of D = h / N (default 1)")
    a = ap.parse_args()
    if a.layers < 1:
        sys.exit("--layers: give 1 or more")
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "beam.toml").write_text(scenario(a.layers))
    packings = a.packings.split(",")
    jobs = [(p, ang, s) for p in packings for ang in ANGLES for s in range(1, a.seeds + 1)]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for p, ang, s, r in pool.map(lambda j: run_one(a.icedem, out, *j), jobs):
            results.setdefault(p, {}).setdefault(ang, []).append(r)
    span, width = 20 * H, 12 * H
    summary, failed = {"layers": a.layers, "particle_diameter_m": H / a.layers}, False
    print(f"beams cut from sheets of {a.layers} layer(s) of D = {H / a.layers:.6g} m, h = {H} m, "
          f"span 20 h, width 12 h, {a.seeds} seeds; mean +- 95 % interval")
    for p in packings:
        summary[p] = {}
        for ang in ANGLES:
            rs = results[p][ang]
            rig = [r["elastic_slope_N_per_m"] * span ** 3 / (48 * width) for r in rs]
            sig = [r["flexural_strength_Pa"] for r in rs]
            summary[p][ang] = {"rigidity_N_m": stats(rig), "flexural_strength_Pa": stats(sig)}
            s1, s2 = summary[p][ang]["rigidity_N_m"], summary[p][ang]["flexural_strength_Pa"]
            print(f"{p:9s} {ang:4.0f} deg: EI/b = {s1['mean']:7.2f} +- {s1['ci95_half_width']:6.2f}"
                  f" N m, sigma_f = {s2['mean'] / 1e3:7.2f} +- {s2['ci95_half_width'] / 1e3:6.2f}"
                  f" kPa")
        for q in ("rigidity_N_m", "flexural_strength_Pa"):
            means = [summary[p][ang][q]["mean"] for ang in ANGLES]
            spread = max(means) / min(means)
            summary[p][f"{q}_max_over_min"] = spread
            print(f"{p:9s} {q}: largest / smallest orientation mean = {spread:.3f}")
            if p.startswith("random") and spread > 1.10:
                failed = True
    (out / "isotropy.json").write_text(json.dumps(summary, indent=2) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
