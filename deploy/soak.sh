#!/usr/bin/env bash
# Soak run: one long datri-launch run, the memory and CPU of every process sampled as it goes.
#
#   deploy/soak.sh [options] [-- extra datri-launch arguments]
#
#   -m, --minutes M     how long the run lasts; then it is stopped (SIGINT)         [30]
#   -c, --config FILE   scenario                               [deploy/scenarios/default.yaml]
#   -o, --out DIR       output folder: soak.csv, soak.md, the run's own output   [datri-out/soak]
#   -i, --interval S    seconds between samples                                     [5]
#   --set key=value     scenario override (repeatable), as for datri-launch
#   -h, --help          this text
#
# The scenario's episode count is raised to the maximum: the run lasts M minutes. Every
# interval, for each process datri-launch started: resident memory (VmRSS) and CPU time
# (utime + stime) from /proc, one CSV row each (soak.csv: t_s, process, pid, rss_kb, cpu_s).
# At the end, soak.md tabulates per process: RSS at the first sample, the last and the maximum,
# the RSS growth over the run in kB per hour (least-squares slope over the second half, where
# start-up allocations are over), and the mean CPU share of one core. Environment:
# DATRI_BUILD_DIR (build tree, default <repo>/build).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DATRI_BUILD_DIR:-$root/build}
minutes=30 config=$root/deploy/scenarios/default.yaml out=datri-out/soak interval=5
sets=() extra=()
usage() { sed -n '2,/^set -euo/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    -m | --minutes) minutes=$2; shift 2 ;;
    -c | --config) config=$2; shift 2 ;;
    -o | --out) out=$2; shift 2 ;;
    -i | --interval) interval=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "soak.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
[[ $minutes =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak.sh: --minutes must be a number, got '$minutes'" >&2; exit 2; }
[[ $interval =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak.sh: --interval must be a number, got '$interval'" >&2; exit 2; }
[[ -f $config ]] || { echo "soak.sh: no scenario file '$config'" >&2; exit 2; }
launch=$build/deploy/launcher/datri-launch
[[ -x $launch ]] || { echo "soak.sh: no $launch (build first: deploy/build.sh)" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
csv=$out/soak.csv
hz=$(getconf CLK_TCK)

# Enough episodes for the whole run, however early they end (a termination ends one early).
"$launch" -c "$config" "${sets[@]}" --print-config >"$out/scenario.yaml"
# top-level SECTION's KEY in the printed scenario (two-space indented children).
field() { awk -v s="$1:" -v k="  $2:" '/^[^ #]/ {in_s = ($1 == s)} in_s && index($0, k) == 1 {print $2; exit}' "$out/scenario.yaml"; }
episode_s=$(field system episode_s)
python3 -c "import sys; sys.exit(float('$episode_s') > 0)" && episode_s=$(field env episode_s)
scale=$(field system time_scale)
episodes=100000

echo "soak: $config for $minutes min (episodes of up to ${episode_s} s at time scale $scale), sampling every ${interval} s into $csv"
"$launch" -c "$config" "${sets[@]}" --set "system.output=$out/run" --set "system.episodes=$episodes" \
  --no-figures "${extra[@]}" >"$out/launch.log" 2>&1 &
lpid=$!

# name PID: the process's name in the run (agent_<i>, estimator, ...).
name() {
  local cmd
  cmd=$(tr '\0' ' ' <"/proc/$1/cmdline" 2>/dev/null) || return 1
  case "$cmd" in
    *datri-agent*) echo "agent_$(sed -n 's/.*--id \([0-9]*\).*/\1/p' <<<"$cmd")" ;;
    *datri-*) basename "${cmd%% *}" | sed 's/^datri-//' ;;
    *) return 1 ;;
  esac
}

echo "t_s,process,pid,rss_kb,cpu_s" >"$csv"
start=$(date +%s.%N)
end=$(python3 -c "print($start + $minutes * 60)")
while kill -0 "$lpid" 2>/dev/null; do
  now=$(date +%s.%N)
  (( $(python3 -c "print(int($now >= $end))") )) && break
  t=$(python3 -c "print(f'{$now - $start:.1f}')")
  for pid in $(pgrep -P "$lpid" || true) "$lpid"; do
    if [[ $pid == "$lpid" ]]; then n=launcher; else n=$(name "$pid") || continue; fi
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null) || continue
    # Fields 14 and 15 of /proc/PID/stat (after the parenthesised command name).
    ticks=$(sed 's/^.*) //' "/proc/$pid/stat" 2>/dev/null | awk '{print $12 + $13}') || continue
    [[ -n $rss && -n $ticks ]] || continue
    echo "$t,$n,$pid,$rss,$(python3 -c "print($ticks / $hz)")" >>"$csv"
  done
  sleep "$interval"
done
if kill -0 "$lpid" 2>/dev/null; then
  kill -INT "$lpid"
  wait "$lpid" || true
  rc=stopped
else
  wait "$lpid" && rc=0 || rc=$?
fi
echo "soak: run ended ($rc); log $out/launch.log"

python3 - "$csv" "$out/soak.md" "$config" "$minutes" <<'PY'
import csv, sys
from collections import defaultdict
path, md_path, config, minutes = sys.argv[1:5]
rows = defaultdict(list)
for r in csv.DictReader(open(path)):
    rows[r["process"]].append((float(r["t_s"]), int(r["pid"]), int(r["rss_kb"]), float(r["cpu_s"])))
def slope(pts):
    n = len(pts)
    if n < 2: return 0.0
    mx = sum(x for x, _ in pts) / n; my = sum(y for _, y in pts) / n
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx else 0.0
lines = [f"# Soak: {config}, {minutes} min", "",
         "| process | samples | restarts | RSS first (MB) | RSS last (MB) | RSS max (MB) | RSS growth, 2nd half (kB/h) | CPU (% of a core) |",
         "|---|---|---|---|---|---|---|---|"]
for name in sorted(rows):
    s = rows[name]
    pids = sorted({p for _, p, _, _ in s})
    last_pid = s[-1][1]
    half = [(t, rss) for t, pid, rss, _ in s if t >= s[-1][0] / 2 and pid == last_pid]
    # CPU share per incarnation (a restarted process starts its counter again).
    cpu = 0.0; span = 0.0
    for pid in pids:
        ps = [x for x in s if x[1] == pid]
        cpu += ps[-1][3] - ps[0][3]; span += ps[-1][0] - ps[0][0]
    lines.append(f"| {name} | {len(s)} | {len(pids) - 1} | {s[0][2] / 1024:.1f} | {s[-1][2] / 1024:.1f} | "
                 f"{max(x[2] for x in s) / 1024:.1f} | {slope(half) * 3600:.0f} | "
                 f"{100 * cpu / span if span else 0:.1f} |")
open(md_path, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
echo "soak: $out/soak.md"
