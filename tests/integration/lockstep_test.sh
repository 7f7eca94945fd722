#!/usr/bin/env bash
# Lockstep equality: the distributed system on the step-locked clock reproduces the vectorized
# simulator exactly. Runs
#   datri-launch --config SCENARIO --lockstep --trace a.csv          (every process, over DDS)
#   datri-eval --config SCENARIO --envs 1 --seed S --trace b.csv   (one world, in process)
# for the scenario's seed and episodes, in the default (`paper`) world whatever world the
# scenario names, unless a flag sets env.world (its hidden targets, correlated misses and
# correlated pose noise are the state that has to agree across processes), and requires the
# two traces to be identical byte for
# byte (doubles printed with 17 significant digits: any difference in any draw, stream, record,
# view, reward, termination or estimate shows).
#   lockstep_test.sh <datri-launch> <datri-eval> <scenario> <domain> <policy> [launcher flags...]
# (e.g. --dds=inproc: every node a thread of datri-launch over the in-process bus). A launcher
# flag `--set env.KEY=VALUE` is given to datri-eval too, as `--set KEY=VALUE`.
set -uo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 5 ]] || { usage >&2; exit 2; }
launcher=$1 eval=$2 scenario=$3 domain=$4 policy=$5
shift 5
eval_set=()
args=("$@")
for ((i = 0; i + 1 < ${#args[@]}; ++i)); do
  [[ ${args[i]} == --set && ${args[i + 1]} == env.* ]] && eval_set+=(--set "${args[i + 1]#env.}")
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
episodes=2
seed=$(sed -n 's/^ *seed: *\([0-9]*\).*/\1/p' "$scenario" | head -1)
seed=${seed:-1}
"$launcher" --config "$scenario" --lockstep --trace "$out/a.csv" --set "system.output=$out/run" \
  --set "system.domain_id=$domain" --set "system.episodes=$episodes" \
  --set "system.policy=$policy" --set env.world=paper "$@" >"$out/launch.log" 2>&1
rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: datri-launch exit $rc"; tail -30 "$out/launch.log"; exit 1; }
"$eval" --config "$scenario" --set world=paper "${eval_set[@]}" --policy "$policy" --episodes "$episodes" --envs 1 --threads 1 \
  --seed "$seed" --trace "$out/b.csv" --trace-episodes "$episodes" -q >"$out/eval.log" 2>&1 ||
  { echo "FAIL: datri-eval"; cat "$out/eval.log"; exit 1; }
rows=$(($(wc -l <"$out/b.csv") - 1))
[[ $rows -gt 0 ]] || { echo "FAIL: empty trace"; exit 1; }
if ! cmp -s "$out/a.csv" "$out/b.csv"; then
  echo "FAIL: traces differ ($(wc -l <"$out/a.csv") vs $((rows + 1)) lines); first difference:"
  diff <(tr ',' '\n' < <(diff "$out/a.csv" "$out/b.csv" | sed -n '2p')) \
       <(tr ',' '\n' < <(diff "$out/a.csv" "$out/b.csv" | grep '^>' | head -1)) | head -10
  diff "$out/a.csv" "$out/b.csv" | head -4 | cut -c1-300
  exit 1
fi
# The estimator's TargetTrack is in the comparison: a valid estimate starts a track, so a trace
# with valid steps must hold tracked ones.
read -r valid tracked < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "est_valid") v = i;
                                    if ($i == "track_valid") c = i }; next }
                                  { if ($v == 1) ++nv; if ($c == 1) ++nt }
                                  END { print nv + 0, nt + 0 }' "$out/a.csv")
[[ $valid -eq 0 || $tracked -gt 0 ]] || { echo "FAIL: $valid valid steps but no tracked one"; exit 1; }
# With the track in the observation, a run without tracks would not exercise it.
if [[ " ${eval_set[*]} " == *" observation.use_track=true "* && $tracked -eq 0 ]]; then
  echo "FAIL: observation.use_track without a tracked step: the track block went unexercised"
  exit 1
fi
echo "PASS: $rows trace rows identical, $valid valid, $tracked tracked ($(basename "$scenario") $*, policy $(basename "$policy"))"
