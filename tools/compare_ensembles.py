#!/usr/bin/env python3
"""Do two ensembles differ? For every statistic that both ensemble.json files hold (maximum,
mean peak, peak count, median interval, dominant frequency, broken bonds, breaking length), the
difference of the means B - A with its 95 % Welch interval (unequal variances, Welch-
Satterthwaite degrees of freedom). The two agree on a statistic when that interval holds zero,
and differ when it does not; with fewer than two runs on either side nothing can be said.

usage: tools/compare_ensembles.py ENSEMBLE_A ENSEMBLE_B [--only KEY,KEY] [--out FILE.json]
       tools/compare_ensembles.py --chain E1 E2 E3 ... [--labels L1,L2,...] [--only KEY,KEY]
                                  [--out FILE.json]
       tools/compare_ensembles.py ENSEMBLE --run RUN_FOLDER [--only KEY,KEY] [--out FILE.json]
ENSEMBLE_* is an ensemble folder or its ensemble.json. With --chain (an ablation: each ensemble
one change from the one before), prints per statistic each ensemble's mean with its 95 %
Student-t interval and each step's difference from the one before with its Welch interval; with
--only, exits 1 when any step differs on those statistics. Each verdict is a test at 95 %: over
many steps and statistics, about one in twenty "differ" is expected by chance alone. Prints a Markdown table; with --only,
exits 1 when any of those statistics differ (or cannot be compared), 0 otherwise (a check that
a change, e.g. the time step halved, leaves them alone within what the ensembles can tell: few or
scattered runs give wide intervals, which agree easily, so read the half-widths too). An
ensemble that is not finished is refused.

With --run, one run (a run folder's analysis.json and summary.json, read as icedem ensemble reads
its runs) is set against the ensemble's 95 % prediction interval for one new run, mean +-
t_{0.975, n-1} sd sqrt(1 + 1/n): a statistic of the run outside it differs from the ensemble by
more than the ensemble's own scatter, one inside it does not (and a single run cannot tell an
effect smaller than that scatter). With --only, exits 1 when any of those statistics lies outside
(or cannot be compared)."""
import argparse
import json
import math
import pathlib
import sys

# the statistics are the icedem module's (analysis/statistics in C++, as icedem ensemble's own:
# tools/install-python.sh, or PYTHONPATH=build/release/python)
try:
    import icedem
except ImportError as e:  # pragma: no cover - said to the user
    sys.exit(f"compare_ensembles.py: the icedem module is needed for its statistics ({e}): "
             "run tools/install-python.sh or set PYTHONPATH=build/release/python")


def t975(df):
    """The 97.5 % quantile of Student's t for df > 0 degrees of freedom (fractional too)."""
    return 1.959963984540054 if math.isinf(df) else icedem.student_t_quantile(0.975, df)


def welch(a_values, b_values):
    """Difference of means b - a, its 95 % half-width and the Welch-Satterthwaite df; None for
    the half-width and df when either side has fewer than two values (df None, half-width 0
    without scatter)."""
    w = icedem.welch_difference(a_values, b_values)
    return {"difference": w["difference"], "half_width": w["half_width"], "df": w["df"]}


def load(path):
    p = pathlib.Path(path)
    if p.is_dir():
        p = p / "ensemble.json"
    try:
        j = json.loads(p.read_text())
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{p}: {e}")
    if "statistics" not in j or j.get("status") != "completed":
        sys.exit(f"{p}: the ensemble is not finished (status {j.get('status')!r}): finish it "
                 "with icedem ensemble --resume")
    return p, j


def values(stat):
    return [v for v in stat.get("values", []) if v is not None]


def compare(a, b, keys=None):
    rows = []
    for key in (keys or [k for k in a["statistics"] if k in b["statistics"]]):
        if key not in a["statistics"] or key not in b["statistics"]:
            rows.append({"statistic": key, "verdict": "missing"})
            continue
        va, vb = values(a["statistics"][key]), values(b["statistics"][key])
        if not va or not vb:
            rows.append({"statistic": key, "verdict": "missing"})
            continue
        w = welch(va, vb)
        if w["half_width"] is None:
            verdict = "too few runs"
        else:
            verdict = "differ" if abs(w["difference"]) > w["half_width"] else "agree"
        rows.append({"statistic": key, "n_a": len(va), "mean_a": sum(va) / len(va),
                     "n_b": len(vb), "mean_b": sum(vb) / len(vb), **w, "verdict": verdict})
    return rows


def run_statistics(folder):
    """A run folder's statistics under the ensemble's keys (as icedem ensemble reads a run: no
    mean peak without a peak, no median interval without two)."""
    d = pathlib.Path(folder)
    try:
        a = json.loads((d / "analysis.json").read_text())
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{d}: no analysis of the run ({e}): analyse it with icedem analyze")
    try:
        summary = json.loads((d / "summary.json").read_text())
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{d}: no summary of the run ({e})")
    if summary.get("status") != "completed":  # as icedem ensemble, which counts completed runs
        sys.exit(f"{d}: the run is not completed (status {summary.get('status')!r})")

    def number(j, key):  # a number, or None (missing, null or not a number)
        v = j.get(key) if isinstance(j, dict) else None
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None

    count = number(a, "peak_count")
    s = {"max_force_N": number(a, "max_force_N"), "peak_count": count,
         "mean_peak_force_N": number(a, "mean_peak_force_N") if count and count >= 1 else None,
         "median_peak_interval_s":
             number(a, "median_peak_interval_s") if count and count >= 2 else None,
         "dominant_frequency_Hz": number(a, "dominant_frequency_Hz"),
         "median_breaking_length_m": number(a.get("breaking_length"), "median_m"),
         "broken_bonds": number(summary, "broken_bonds")}
    return s


def predict(ensemble, run, keys=None):
    """Per statistic: the run's value against the ensemble's 95 % prediction interval for one
    new run."""
    rows = []
    for key in (keys or [k for k in ensemble["statistics"] if k in run]):
        vals = values(ensemble["statistics"].get(key, {}))
        x = run.get(key)
        if x is None or not vals:
            rows.append({"statistic": key, "verdict": "missing"})
            continue
        n = len(vals)
        m = sum(vals) / n
        row = {"statistic": key, "run": x, "n": n, "mean": m, "difference": x - m}
        if n < 2:
            rows.append({**row, "half_width": None, "verdict": "too few runs"})
            continue
        sd = math.sqrt(sum((v - m) ** 2 for v in vals) / (n - 1))
        hw = t975(n - 1) * sd * math.sqrt(1.0 + 1.0 / n)
        rows.append({**row, "sd": sd, "half_width": hw,
                     "verdict": "outside" if abs(x - m) > hw else "inside"})
    return rows


def main_run(args):
    pe, e = load(args.ensembles[0])
    keys = args.only.split(",") if args.only else None
    rows = predict(e, run_statistics(args.run), keys)
    print(f"ensemble: {pe} ({e.get('completed_runs')} runs)  run: {args.run}")
    print("| statistic | run | ensemble mean (n) | 95 % prediction interval for one run | "
          "run - mean | verdict |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        if "run" not in r:
            print(f"| {r['statistic']} | | | | | {r['verdict']} |")
            continue
        hw = r["half_width"]
        band = "-" if hw is None else f"{r['mean'] - hw:.4g} to {r['mean'] + hw:.4g}"
        print(f"| {r['statistic']} | {r['run']:.4g} | {r['mean']:.4g} ({r['n']}) | {band} | "
              f"{r['difference']:+.4g} | {r['verdict']} |")
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(
            {"ensemble": str(pe), "run": str(args.run), "rows": rows}, indent=2) + "\n")
    if keys:
        bad = [r["statistic"] for r in rows if r["verdict"] != "inside"]
        print("PASS" if not bad else f"FAIL: {', '.join(bad)}")
        return 1 if bad else 0
    return 0


def mean_interval(vals):
    """Mean and the half-width of its 95 % Student-t interval (None for one value)."""
    m = icedem.mean_interval(vals)
    return m["mean"], m["half_width"]


def chain(ensembles, keys=None):
    """Per statistic, per ensemble: n, mean, its interval, and the step from the one before."""
    first = ensembles[0]["statistics"]
    keys = keys or [k for k in first if all(k in e["statistics"] for e in ensembles)]
    table = {}
    for key in keys:
        rows = []
        for i, e in enumerate(ensembles):
            st = e["statistics"].get(key)
            vals = values(st) if st else []
            if not vals:
                rows.append({"n": 0, "verdict": "missing"})
                continue
            m, hw = mean_interval(vals)
            row = {"n": len(vals), "mean": m, "half_width": hw}
            if i > 0 and rows[-1]["n"] > 0:
                prev = values(ensembles[i - 1]["statistics"][key])
                w = welch(prev, vals)
                if w["half_width"] is None:
                    verdict = "too few runs"
                else:
                    verdict = "differ" if abs(w["difference"]) > w["half_width"] else "agree"
                row["step"] = {**w, "verdict": verdict}
            rows.append(row)
        table[key] = rows
    return table


def two_digits(x):
    """x to two significant digits, written without an exponent (120, not 1.2e+02) from 1e-4 up
    to 1e6 (beyond, Python's g format writes one)."""
    return f"{float(f'{x:.2g}'):g}" if abs(x) < 1e15 else f"{x:.2g}"


def fmt(x, hw):
    return f"{x:.4g}" + ("" if hw is None else f" +- {two_digits(hw)}")


def main_chain(args):
    loaded = [load(e) for e in args.ensembles]
    labels = args.labels.split(",") if args.labels else [str(p.parent) for p, _ in loaded]
    if len(labels) != len(loaded):
        sys.exit(f"--labels: {len(labels)} labels for {len(loaded)} ensembles")
    keys = args.only.split(",") if args.only else None
    table = chain([j for _, j in loaded], keys)
    for key, rows in table.items():
        print(f"\n{key}\n")
        print("| ensemble | n | mean +- 95 % | step from the row above +- 95 % (Welch) | verdict |")
        print("|---|---|---|---|---|")
        for label, r in zip(labels, rows):
            if r["n"] == 0:
                print(f"| {label} | 0 | | | missing |")
                continue
            step, verdict = "", ""
            if "step" in r:
                w = r["step"]
                hw = w["half_width"]
                step = f"{w['difference']:+.4g}" + ("" if hw is None else f" +- {two_digits(hw)}")
                verdict = w["verdict"]
            print(f"| {label} | {r['n']} | {fmt(r['mean'], r['half_width'])} | {step} | "
                  f"{verdict} |")
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(
            {"ensembles": [str(p) for p, _ in loaded], "labels": labels, "statistics": table},
            indent=2) + "\n")
    if keys:  # every step must agree on them
        bad = sorted({f"{key} ({labels[i]})" for key, rows in table.items()
                      for i, r in enumerate(rows)
                      if i > 0 and r.get("step", {}).get("verdict") != "agree"})
        print("PASS" if not bad else f"FAIL: {', '.join(bad)}")
        return 1 if bad else 0
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ensembles", nargs="+", metavar="ENSEMBLE")
    ap.add_argument("--chain", action="store_true",
                    help="any number of ensembles, each compared with the one before")
    ap.add_argument("--labels", help="with --chain: comma-separated names of the ensembles")
    ap.add_argument("--only", help="comma-separated statistics that must agree (exit 1 if not)")
    ap.add_argument("--run", metavar="RUN_FOLDER",
                    help="one run against the ensemble's 95 %% prediction interval for one run")
    ap.add_argument("--out")
    args = ap.parse_args()
    if args.run:
        if args.chain or args.labels or len(args.ensembles) != 1:
            ap.error("--run takes one ensemble (and no --chain or --labels)")
        return main_run(args)
    if args.chain:
        if len(args.ensembles) < 2:
            ap.error("--chain needs two or more ensembles")
        return main_chain(args)
    if len(args.ensembles) != 2 or args.labels:
        ap.error("give two ensembles (or --chain for more, with --labels)")
    pa, a = load(args.ensembles[0])
    pb, b = load(args.ensembles[1])
    keys = args.only.split(",") if args.only else None
    rows = compare(a, b, keys)
    print(f"A: {pa} ({a.get('completed_runs')} runs)  B: {pb} ({b.get('completed_runs')} runs)")
    print("| statistic | A mean (n) | B mean (n) | B - A +- 95 % (Welch) | verdict |")
    print("|---|---|---|---|---|")
    for r in rows:
        if "mean_a" not in r:
            print(f"| {r['statistic']} | | | | {r['verdict']} |")
            continue
        hw = "-" if r["half_width"] is None else f"{r['half_width']:.4g}"
        print(f"| {r['statistic']} | {r['mean_a']:.4g} ({r['n_a']}) | {r['mean_b']:.4g} "
              f"({r['n_b']}) | {r['difference']:+.4g} +- {hw} | {r['verdict']} |")
    if args.out:
        pathlib.Path(args.out).write_text(json.dumps(
            {"a": str(pa), "b": str(pb), "rows": rows}, indent=2) + "\n")
    if keys:
        bad = [r["statistic"] for r in rows if r["verdict"] != "agree"]
        print("PASS" if not bad else f"FAIL: {', '.join(bad)}")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
