#!/usr/bin/env bash
# datri-launch's report has the run's figures: a short run (the nodes as threads, no DDS) leaves
# trace.csv and figures/timeseries.png and trajectories.png (PNGs of 800x500, read from their
# IHDR) in the report folder, each linked from report.md; without gnuplot the run still exits 0,
# warns, and writes the report without figures.
#   report_figures_test.sh <datri-launch> <scenario>
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 2 ]] || { usage >&2; exit 2; }
launcher=$1 scenario=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Width and height of a PNG: the signature, then IHDR (length 13) with big-endian width, height.
png_size() {
  [[ $(od -An -tx1 -N8 "$1" | tr -d ' \n') == 89504e470d0a1a0a ]] || { echo "not a PNG"; return; }
  [[ $(od -An -c -j12 -N4 "$1" | tr -d ' \n') == IHDR ]] || { echo "no IHDR"; return; }
  echo "$(( 0x$(od -An -tx1 -j16 -N4 "$1" | tr -d ' \n') ))x$(( 0x$(od -An -tx1 -j20 -N4 "$1" | tr -d ' \n') ))"
}

"$launcher" --config "$scenario" --dds inproc --set "system.output=$out/a" >"$out/a.log" 2>&1 ||
  { tail -20 "$out/a.log"; fail "datri-launch exited $?"; }
report=$out/a/report
[[ -s $report/trace.csv ]] || fail "no trace.csv in the report folder"
for f in timeseries trajectories; do
  [[ -f $report/figures/$f.png ]] || { tail -5 "$out/a.log"; fail "no figures/$f.png"; }
  size=$(png_size "$report/figures/$f.png")
  [[ $size == 800x500 ]] || fail "figures/$f.png: $size, expected 800x500"
  grep -qF "](figures/$f.png)" "$report/report.md" || fail "report.md does not link figures/$f.png"
done
grep -qF '"figures/timeseries.png"' "$report/report.json" || fail "report.json lists no figures"

DATRI_GNUPLOT=/nonexistent/gnuplot "$launcher" --config "$scenario" --dds inproc \
  --set "system.output=$out/b" >"$out/b.log" 2>&1 || { tail -20 "$out/b.log"; fail "without gnuplot the run failed"; }
grep -q "datri-plot needs gnuplot (apt-get install gnuplot-nox)" "$out/b.log" ||
  fail "no warning that gnuplot is missing"
[[ -s $out/b/report/report.md ]] || fail "no report without gnuplot"
grep -q "## Figures" "$out/b/report/report.md" && fail "report.md links figures that were not drawn"
[[ -e $out/b/report/figures ]] && fail "a figures folder without gnuplot"
echo "PASS: figures $(ls "$report/figures" | tr '\n' ' ')"
