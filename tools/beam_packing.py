#!/usr/bin/env python3
"""Packing of random bending beams, generated at their own size against cut from a larger sheet:
particles, bonds, in-plane area fraction and coordination that `icedem check` reports, for the
calibration's beams (D = h = L = 0.1 m, span 6 h, width 10 D, s = 0.2, Weibull m = 5), several
seeds each; prints the mean and 95 % Student-t interval of each, and, given the calibration sweeps'
tables, the correlation of each test's strength with its bond count and area fraction.

usage: tools/beam_packing.py ICEDEM [--seeds N] [--generated SWEEP.md] [--cut SWEEP.md]"""
import argparse
import re
import statistics
import subprocess

import icedem

SETTINGS = ["ice.packing=random", "ice.size_dispersion=0.2", "bond.strength_distribution=weibull",
            "bond.weibull_modulus=5", "bending.kinematic=true", "ice.thickness=0.1",
            "ice.particle_diameter=0.1", "ice.width=1.0"]


def packing(binary, scenario, cut, seed):
    args = [binary, "check", scenario]
    for kv in SETTINGS + [f"bending.cut={'true' if cut else 'false'}", f"run.seed={seed}"]:
        args += ["--set", kv]
    text = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    m = re.search(r"model: (\d+) particles.*?, (\d+) bonds", text)
    a = re.search(r"area fraction ([0-9.]+), coordination ([0-9.]+)", text)
    return {"particles": int(m.group(1)), "bonds": int(m.group(2)),
            "area_fraction": float(a.group(1)), "coordination": float(a.group(2))}


def strengths(table):
    """seed -> sigma_f / sigma_b of a sweep's Markdown table"""
    out = {}
    for line in open(table):
        c = [x.strip() for x in line.split("|")]
        if len(c) > 10 and c[3].isdigit():
            out[int(c[3])] = float(c[9])
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("icedem")
    p.add_argument("--scenario", default="scenarios/three-point-bending.toml")
    p.add_argument("--seeds", type=int, default=24)
    p.add_argument("--generated", help="the sweep table of generated beams")
    p.add_argument("--cut", help="the sweep table of cut beams")
    a = p.parse_args()
    for cut, table in ((False, a.generated), (True, a.cut)):
        rows = {s: packing(a.icedem, a.scenario, cut, s) for s in range(1, a.seeds + 1)}
        name = "cut" if cut else "generated"
        for key in ("particles", "bonds", "area_fraction", "coordination"):
            m = icedem.mean_interval([r[key] for r in rows.values()])
            print(f"{name:9} {key:13} {m['mean']:.4g} +- {m['half_width']:.2g} (n = {m['n']})")
        if table:
            t = strengths(table)
            seeds = [s for s in rows if s in t]
            ratio = [t[s] for s in seeds]
            for key in ("bonds", "area_fraction"):
                r = statistics.correlation([rows[s][key] for s in seeds], ratio)
                print(f"{name:9} correlation of sigma_f / sigma_b with {key}: {r:.2f} "
                      f"({len(seeds)} tests)")


if __name__ == "__main__":
    main()
