#!/usr/bin/env bash
# The HSVA test 1010 sensitivity study: the shortened case of tools/main-job.sh run with the cone
# angle at 45, 52 and 60 degrees, square and hexagonal packing, and the time step halved; then
# one table (sensitivity.md, sensitivity.csv) of the load statistics of every case.
#
# usage: tools/sensitivity.sh [OUT_DIR] [CASE...]
#   OUT_DIR  where the run folders and the table go (default: sensitivity-out)
#   CASE     any of: base angle45 angle52 hexagonal dt_half (default: all). A case whose folder
#            already holds a finished run is not run again (delete the folder to rerun it).
# Environment: ICEDEM (the program, default build/release/icedem), DURATION (simulated seconds,
# default 8), THREADS (default 0: all cores). Each case takes about as long as the main job
# (dt_half twice as long): about an hour for all five on a 2-core machine.
set -euo pipefail
# OUT_DIR and ICEDEM are taken relative to the caller's folder
out=$(realpath -m "${1:-sensitivity-out}")
shift || true
icedem=$(realpath -m "${ICEDEM:-$(dirname "$0")/../build/release/icedem}")
cd "$(dirname "$0")/.."
# shellcheck source=tools/hsva-short.sh
source tools/hsva-short.sh
duration=${DURATION:-$hsva_short_duration}
threads=${THREADS:-0}
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(base angle45 angle52 hexagonal dt_half)
mkdir -p "$out"
failed=0
for c in "${cases[@]}"; do
  case "$c" in
    base) extra=() ;;
    angle45) extra=(--set structure.cone_angle_deg=45) ;;
    angle52) extra=(--set structure.cone_angle_deg=52) ;;
    hexagonal) extra=(--set ice.packing=hexagonal) ;;
    dt_half) extra=(--set run.time_step_safety=0.25) ;;  # the automatic dt is safety x bound
    *) echo "sensitivity.sh: unknown case '$c' (base angle45 angle52 hexagonal dt_half)" >&2
       exit 2 ;;
  esac
  dir="$out/$c"
  # a finished run of the same duration is kept
  if [ -f "$dir/analysis.json" ] && grep -q '"status": "completed"' "$dir/summary.json" &&
     grep -Eq "^duration = ${duration}(\.0)?\$" "$dir/scenario.resolved.toml"; then
    echo "$c: done before, kept ($dir)"
    continue
  fi
  echo "$c: running into $dir"
  "$icedem" run scenarios/hsva-1010.toml "${hsva_short[@]}" --duration "$duration" \
    --threads "$threads" "${extra[@]}" --out "$dir" --force --quiet ||
    { echo "$c: failed (exit $?); the table leaves it out" >&2; failed=1; }
done
python3 - "$out" <<'EOF'
import csv, json, os, sys
out = sys.argv[1]
order = ["base", "angle45", "angle52", "hexagonal", "dt_half"]
label = {"base": "60 deg, square (base)", "angle45": "45 deg", "angle52": "52 deg",
         "hexagonal": "hexagonal packing", "dt_half": "time step halved"}
cols = ["case", "particles", "time_step_s", "max_force_N", "mean_peak_force_N",
        "peak_force_std_N", "peak_count", "median_peak_interval_s", "dominant_frequency_Hz",
        "broken_bonds", "bending_failure_fraction", "iso19906_ralston_N",
        "iso19906_croasdale_N", "wall_time_s"]
rows = []
for c in order:
    path = os.path.join(out, c, "summary.json")
    if not os.path.exists(path):
        continue
    with open(path) as f:
        s = json.load(f)
    rows.append({"case": c, **{k: s.get(k) for k in cols[1:]}})
with open(os.path.join(out, "sensitivity.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=cols)
    w.writeheader()
    w.writerows(rows)
base = next((r for r in rows if r["case"] == "base"), None)
def cell(r, k, digits):
    v = r[k]
    if v is None:
        return "-"
    text = f"{v:.{digits}f}"
    if base and r is not base and k in ("max_force_N", "mean_peak_force_N") and base[k]:
        text += f" ({100 * (v / base[k] - 1):+.0f} %)"
    return text
lines = ["| case | particles | dt [s] | max [N] | mean peak [N] | std [N] | peaks | median interval [s] | PSD max [Hz] | broken bonds | bending-dominated | Ralston [N] | Croasdale [N] | wall [s] |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append("| " + " | ".join([label[r["case"]], str(r["particles"]), f"{r['time_step_s']:.3g}",
        cell(r, "max_force_N", 1), cell(r, "mean_peak_force_N", 1), cell(r, "peak_force_std_N", 1),
        str(r["peak_count"]), cell(r, "median_peak_interval_s", 2),
        cell(r, "dominant_frequency_Hz", 2), str(r["broken_bonds"]),
        "-" if r["bending_failure_fraction"] is None else f"{100 * r['bending_failure_fraction']:.0f} %",
        cell(r, "iso19906_ralston_N", 1), cell(r, "iso19906_croasdale_N", 1),
        f"{r['wall_time_s']:.0f}"]) + " |")
with open(os.path.join(out, "sensitivity.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF
exit "$failed"
