"""Plot of `icedem calibrate sweep` (run by icedem with the folder as its argument): flexural
strength against D/h for each specimen size, the fit sigma_f = a exp(-D/h / b) + c, and the
paper's Eq. 4 scaled to the sweep's bond strength. Writes sweep.png into the folder."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

folder = sys.argv[1]
with open(os.path.join(folder, "fit.json"), encoding="utf-8") as f:
    fit = json.load(f)
rows = []
with open(os.path.join(folder, "sweep.csv"), encoding="utf-8", newline="") as f:
    rows = list(csv.DictReader(f))

bond0 = fit["reference_bond_strength_Pa"]
fig, (ax, res) = plt.subplots(2, 1, figsize=(7.5, 7.0), sharex=True,
                              gridspec_kw={"height_ratios": [3, 1]})
sizes = sorted({float(r["size_m"]) for r in rows})
markers = "osD^v<>"
for k, size in enumerate(sizes):
    pts = [r for r in rows if float(r["size_m"]) == size]
    x = np.array([float(r["modelled_ratio"]) for r in pts])
    y = np.array([float(r["flexural_strength_Pa"]) for r in pts]) / 1e6
    failed = np.array([r["failed"] == "1" for r in pts])
    m = markers[k % len(markers)]
    ax.plot(x[failed], y[failed], m, mfc="none", ms=8, label=f"L = b = h = {size:g} m")
    if (~failed).any():
        ax.plot(x[~failed], y[~failed], m, color="grey", label=f"{size:g} m, did not fail")
    r = np.array([float(p["residual_Pa"]) for p in pts]) / 1e6
    res.plot(x, r, m, mfc="none", ms=7)
xs = np.linspace(min(float(r["modelled_ratio"]) for r in rows if r["modelled_ratio"]),
                 max(float(r["modelled_ratio"]) for r in rows if r["modelled_ratio"]), 300)
a, b, c = fit["a_Pa"], fit["b"], fit["c_Pa"]
ax.plot(xs, (a * np.exp(-xs / b) + c) / 1e6, "k-",
        label=f"fit: {a / 1e6:.3g} exp(-D/h / {b:.3g}) + {c / 1e6:.3g} MPa")
scale = bond0 / 0.6e6
ax.plot(xs, scale * (1.67 * np.exp(-xs / 0.2) + 0.23), "r--",
        label="paper Eq. 4: 1.67 exp(-D/h / 0.2) + 0.23 MPa"
        + (f" (x {scale:.3g})" if abs(scale - 1) > 1e-12 else ""))
ax.axhline(bond0 / 1e6 * 6 * np.pi / 32, color="tab:blue", ls=":", lw=1,
           label="6 pi / 32 sigma_b: one bond in pure bending at M = F S / 4")
ax.set_ylabel("flexural strength sigma_f [MPa]")
ax.set_title(f"Three-point bending, bond strength {bond0 / 1e6:.3g} MPa")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
res.axhline(0.0, color="k", lw=0.8)
res.set_xlabel("D/h = particle diameter / specimen thickness")
res.set_ylabel("residual [MPa]")
res.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(folder, "sweep.png"), dpi=120)
