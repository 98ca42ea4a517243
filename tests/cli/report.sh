#!/usr/bin/env bash
# `icedem report DIR`: a self-contained HTML page whose embedded plots are the PNG files it
# writes beside it and whose table holds the run's own figures; nothing is overwritten without
# --force, a folder that is not a report is never replaced, and missing inputs are named.
# usage: report.sh ICEDEM SCENARIO REFERENCE WORKDIR PYTHON
set -u
icedem=$1 scenario=$2 reference=$3 work=$4 python=$5
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
run="$work/run"
"$icedem" run "$scenario" --out "$run" --quiet --set analysis.flexural_strength=60.6e3 \
  --set analysis.start_time=0 --set "analysis.reference=\"$reference\"" || fail "run"
# no analysis yet: named, exit 2
mkdir -p "$work/bare" && cp "$run/scenario.resolved.toml" "$run/summary.json" "$work/bare/"
out=$("$icedem" report "$work/bare" --python "$python" 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q "icedem analyze" || fail "no analysis: $rc $out"
[ ! -e "$work/bare/report" ] || fail "a report was written without an analysis"

"$icedem" report "$run" --python "$python" || fail "report"
page="$run/report/index.html"
[ -s "$page" ] || fail "no index.html"
"$python" - "$run" <<'PY' || fail "report contents"
import base64, html, json, os, re, sys
run = sys.argv[1]
page = open(os.path.join(run, "report", "index.html"), encoding="utf-8").read()
a = json.load(open(os.path.join(run, "analysis.json")))
images = re.findall(r'<img src="data:image/png;base64,([^"]+)"', page)
files = sorted(f for f in os.listdir(os.path.join(run, "report")) if f.endswith(".png"))
expected = ["breaks.png", "histograms.png", "load.png", "psd.png", "top_views.png"]
assert files == expected, files
embedded = sorted(base64.b64decode(i) for i in images)
on_disk = sorted(open(os.path.join(run, "report", f), "rb").read() for f in files)
assert embedded == on_disk, "the embedded plots are not the PNG files"
assert all(b.startswith(b"\x89PNG\r\n\x1a\n") for b in on_disk)
assert "src=\"http" not in page and "<script" not in page, "the page loads something"
for row in ("This run", "HSVA test 1010 (measured)", "The paper's DEM", "ISO 19906 Ralston",
            "ISO 19906 Croasdale"):
    assert f"<td>{html.escape(row)}" in page, row
this = re.search(r"<tr><td>This run</td><td>([^<]+)</td><td>([^<]+)</td>", page)
assert this, "no row for this run"
assert this.group(1) == f"{a['max_force_N']:.1f}", (this.group(1), a["max_force_N"])
assert this.group(2) == f"{a['mean_peak_force_N']:.1f}", (this.group(2), a["mean_peak_force_N"])
assert f"{a['iso19906_ralston_N']:.1f}" in page and f"{a['iso19906_croasdale_N']:.1f}" in page
assert "Validation targets" in page
PY
# again without --force: refused, the report is kept
before=$(md5sum "$page")
out=$("$icedem" report "$run" --python "$python" 2>&1); rc=$?
[ "$rc" -eq 2 ] && printf '%s' "$out" | grep -q -- "--force" || fail "second report: $rc $out"
[ "$(md5sum "$page")" = "$before" ] || fail "the report changed without --force"
"$icedem" report "$run" --python "$python" --force >/dev/null || fail "report --force"
# --force never replaces a folder that is not a report
mkdir -p "$work/mine" && echo keep > "$work/mine/notes.txt"
out=$("$icedem" report "$run" --out "$work/mine" --force --python "$python" 2>&1); rc=$?
[ "$rc" -eq 2 ] && grep -q keep "$work/mine/notes.txt" || fail "--force on a foreign folder: $rc $out"
# a folder holding a report and something else is not a report folder
mkdir -p "$work/mixed" && cp "$run/report/index.html" "$work/mixed/" && echo keep > "$work/mixed/a.txt"
out=$("$icedem" report "$run" --out "$work/mixed" --force --python "$python" 2>&1); rc=$?
[ "$rc" -eq 2 ] && grep -q keep "$work/mixed/a.txt" || fail "--force on a mixed folder: $rc $out"
# a trailing slash names the same folder; replacing it twice keeps a complete report
for k in 1 2; do
  "$icedem" report "$run" --out "$work/slash/" --force --python "$python" >/dev/null ||
    fail "--out with a trailing slash ($k)"
  [ -s "$work/slash/index.html" ] || fail "no report after --out with a trailing slash ($k)"
done
# a run without peaks still gets its report
mkdir -p "$work/nopeaks" && cp -r "$run"/* "$work/nopeaks/" && rm -rf "$work/nopeaks/report"
head -1 "$run/peaks.csv" > "$work/nopeaks/peaks.csv"
"$icedem" report "$work/nopeaks" --python "$python" >/dev/null || fail "report without peaks"
# an interpreter that cannot be started: named, exit 1, nothing left behind
out=$("$icedem" report "$run" --out "$work/other" --python "$work/no-such-python" 2>&1); rc=$?
[ "$rc" -eq 1 ] && printf '%s' "$out" | grep -q "no-such-python" || fail "bad --python: $rc $out"
[ -z "$(ls -d "$work"/other* 2>/dev/null)" ] || fail "a failed report left files behind"
# an interpreter that ends without reading the script: no SIGPIPE death, nothing left behind
out=$("$icedem" report "$run" --out "$work/other" --python /bin/true 2>&1); rc=$?
[ "$rc" -eq 0 ] && fail "an interpreter that did nothing made a report"
[ "$rc" -lt 128 ] || fail "killed by a signal ($rc): $out"
[ -z "$(ls -d "$work"/other* "$work"/slash.* "$run"/report.* 2>/dev/null)" ] ||
  fail "temporary folders left behind"
echo PASS
