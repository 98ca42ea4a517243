#!/usr/bin/env python3
"""Opens a run folder with icedem's Python module and numpy: the ice load against time (the
record's interval means, with the analysed peaks) and a top view of the sheet at the end of the
run, each particle coloured by its broken bonds.

    python3 examples/plot_run.py small-cone-out [--png run.png]"""
import argparse
import pathlib

import numpy as np

import icedem


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dir", help="a folder written by icedem run (or icedem.run)")
    p.add_argument("--png", help="output figure (default: DIR/run.png)")
    a = p.parse_args()
    folder = pathlib.Path(a.dir)

    forces = np.genfromtxt(folder / "forces.csv", delimiter=",", names=True)
    analysis = icedem.analyze(folder)  # the default choices; writes peaks.csv again
    name = analysis["structure"]
    peaks = np.genfromtxt(folder / "peaks.csv", delimiter=",", names=True, ndmin=1)
    sim = icedem.Simulation.from_run(folder)  # the final state, from the run's checkpoint
    xy, broken = sim.positions[:, :2], sim.broken_bonds

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (load_ax, top_ax) = plt.subplots(2, 1, figsize=(8, 9), height_ratios=[1, 1.3])
    load_ax.plot(forces["time_s"], forces[f"{name}_ice_load_mean_N"], lw=0.7,
                 label="ice load (interval mean)")
    if peaks.size:
        load_ax.plot(peaks["time_s"], peaks["force_N"], "v", color="C3", label="peaks")
    load_ax.set_xlabel("time [s]")
    load_ax.set_ylabel("ice load [N]")
    load_ax.set_title(f"max {analysis['max_force_N']:.1f} N, {analysis['peak_count']} peaks, "
                      f"mean peak {analysis['mean_peak_force_N']:.1f} N")
    load_ax.legend()
    load_ax.grid(alpha=0.3)
    dots = top_ax.scatter(xy[:, 0], xy[:, 1], c=broken, s=4, cmap="viridis")
    for s in sim.structures:
        top_ax.plot(s["position"][0], s["position"][1], "+", color="C3", ms=12)
    top_ax.set_aspect("equal")
    top_ax.set_xlabel("x [m]")
    top_ax.set_ylabel("y [m]")
    top_ax.set_title(f"t = {sim.time:.2f} s: {int(np.count_nonzero(~sim.bond_intact))} of "
                     f"{sim.bond_count} bonds broken")
    fig.colorbar(dots, ax=top_ax, label="broken bonds per particle")
    fig.tight_layout()
    png = pathlib.Path(a.png) if a.png else folder / "run.png"
    fig.savefig(png, dpi=120)
    print(png)


if __name__ == "__main__":
    main()
