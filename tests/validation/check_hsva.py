#!/usr/bin/env python3
"""The HSVA test 1010 validation targets (issue: the headline case), checked on a run folder.

usage:
  check_hsva.py RUN_DIR
      The run's analysis (analysis.json, with the HSVA reference) against the targets: maximum
      within 20 % of the measured 247.06 N, mean peak within 20 % of 165.86 N, most peaks in
      100-200 N, median peak interval in 0.4-1.0 s, PSD maximum in 0.5-2 Hz, and failure mainly
      by bending (more than half of the breaks bending-dominated).
  check_hsva.py --compare RUN_DIR OTHER_DIR [--tolerance T]
      The load statistics of OTHER_DIR (e.g. the time step halved) against RUN_DIR's: maximum,
      mean peak and the dominant frequency within a fraction T (default 0.05) of each other.

Prints one line per target (met / missed) and PASS or FAIL; exits 0 when all are met, 1 otherwise.
"""
import argparse
import json
import os
import sys


def analysis(run_dir):
    path = os.path.join(run_dir, "analysis.json")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        print(f"FAIL: {path}: {e}")
        sys.exit(1)


def report(results):
    for name, value, ok in results:
        print(f"{'met   ' if ok else 'missed'}  {name}: {value}")
    print("PASS" if all(ok for _, _, ok in results) else "FAIL")
    return 0 if all(ok for _, _, ok in results) else 1


def targets(run_dir):
    a = analysis(run_dir)
    ref = a.get("reference")
    if not ref:
        print(f"FAIL: {run_dir}: the analysis has no reference (analysis.reference)")
        return 1
    out = []
    for key, name in (("max_force_N", "maximum"), ("mean_peak_force_N", "mean peak")):
        ratio = a[key] / ref[key]
        out.append((f"{name} within 20 % of {ref[key]:g} N", f"{a[key]:.1f} N ({ratio:.2f} x)",
                    abs(ratio - 1.0) <= 0.2))
    lo, hi = ref["peak_force_range_N"]
    out.append((f"most peaks in {lo:g}-{hi:g} N",
                f"{100 * ref['peaks_in_range_fraction']:.0f} % of {a['peak_count']} peaks",
                ref["peaks_in_range_fraction"] > 0.5))
    lo, hi = ref["peak_interval_range_s"]
    med = a["median_peak_interval_s"]
    out.append((f"median peak interval in {lo:g}-{hi:g} s", f"{med:.3f} s", lo <= med <= hi))
    f = a["dominant_frequency_Hz"]
    out.append(("PSD maximum in 0.5-2 Hz", f"{f:.3f} Hz", 0.5 <= f <= 2.0))
    b = a.get("failure", {}).get("bending_failure_fraction")
    out.append(("failure mainly by bending", "unknown" if b is None else
                f"{100 * b:.0f} % of the breaks bending-dominated", b is not None and b > 0.5))
    return report(out)


def compare(run_dir, other_dir, tolerance):
    a, b = analysis(run_dir), analysis(other_dir)
    out = []
    for key in ("max_force_N", "mean_peak_force_N", "dominant_frequency_Hz"):
        change = b[key] / a[key] - 1.0 if a[key] else float("inf")
        out.append((f"{key} within {100 * tolerance:g} %",
                    f"{a[key]:.4g} -> {b[key]:.4g} ({100 * change:+.1f} %)",
                    abs(change) <= tolerance))
    return report(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir")
    p.add_argument("--compare", metavar="OTHER_DIR")
    p.add_argument("--tolerance", type=float, default=0.05)
    o = p.parse_args()
    return compare(o.run_dir, o.compare, o.tolerance) if o.compare else targets(o.run_dir)


if __name__ == "__main__":
    sys.exit(main())
