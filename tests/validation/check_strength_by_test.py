"""The validation target of issue 31: one flexural strength whatever the test. Reads the
results.json of `tools/strength_by_test.sh` (the floating strips and the in-situ cantilever,
8 seeds each) and asks that each test's mean peak, as a sigma_f equivalent, lie within 10 % of
the sheet's target flexural strength (the closed forms: Hetenyi's, for the slope the beam-column
on the foundation that the horizontal load compresses, 6 P L / (b h^2); docs/models.md), and so
within about 10 % of one another. Prints each test's mean with its 95 % interval.
usage: check_strength_by_test.py RESULTS_JSON; exits 0 when every test meets it, 1 otherwise"""
import json
import math
import sys

TOLERANCE = 0.10

results = json.load(open(sys.argv[1], encoding="utf-8"))
groups = {}
for r in results:
    # a slope's strip is also compressed by the horizontal load: its closed form is the
    # beam-column's (Croasdale's leaves the compression out; benchmark.json gives both)
    key = "peak_sigma_beam_column_over_target" if r["test"] == "strip_slope" else "peak_sigma_over_target"
    groups.setdefault(r["test"], []).append(r[key])
ok = bool(groups)
for test, values in sorted(groups.items()):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else math.nan
    met = abs(mean - 1.0) <= TOLERANCE
    ok = ok and met
    print(f"{test}: peak sigma_f / target = {mean:.3f} (sd {sd:.3f}, n = {n}): "
          f"{'met' if met else 'missed'} (within {TOLERANCE:.0%})")
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
