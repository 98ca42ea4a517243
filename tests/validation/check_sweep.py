"""The default `icedem calibrate sweep` against the fit built into icedem
(data/calibration/fit.json): the same inputs must give the same fit, and every test must have
broken its beam. usage: check_sweep.py SWEEP_DIR BUILT_IN_FIT; exits 0 when it does, 1 otherwise"""
import csv
import json
import sys

sweep, builtin = sys.argv[1], sys.argv[2]
got = json.load(open(f"{sweep}/fit.json", encoding="utf-8"))
want = json.load(open(builtin, encoding="utf-8"))
ok = True
for key in ("a_Pa", "b", "c_Pa", "reference_bond_strength_Pa", "min_diameter_ratio",
            "max_diameter_ratio", "points", "rms_residual_Pa", "max_residual_Pa"):
    g, w = got[key], want[key]
    same = abs(g - w) <= 1e-9 * max(abs(w), 1e-30)
    print(f"{key}: sweep {g!r}, built in {w!r}: {'same' if same else 'DIFFERENT'}")
    ok = ok and same
if got["settings"] != want["settings"]:
    print(f"settings differ: {got['settings']!r} / {want['settings']!r}")
    ok = False
rows = list(csv.DictReader(open(f"{sweep}/sweep.csv", encoding="utf-8")))
unbroken = [r for r in rows if r["failed"] != "1"]
if unbroken:
    print(f"{len(unbroken)} test(s) did not break their beam")
    ok = False
wall = json.load(open(f"{sweep}/sweep.json", encoding="utf-8"))["wall_time_s"]
print(f"{len(rows)} tests in {wall:.0f} s")
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
