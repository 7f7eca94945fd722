#!/usr/bin/env bash
# The main command on a fresh Debian 12 machine: install dependencies, build, then run the default
# scenario (2 agents, emulated channel at the project defaults) with datri-launch and print the
# metrics table. Uses trainer/policies/paper_noisy.policy (trained in the default `paper` world)
# when it exists, else the scripted baseline.
# Extra arguments go to datri-launch (e.g. --dds cyclonedds, --set system.episodes=5).
set -euo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${DATRI_BUILD_DIR:-$root/build}
policy=(--set system.policy=scripted)
if [[ -f $root/trainer/policies/paper_noisy.policy ]]; then
  # The shipped policy, fine-tuned online with the settings for a trained policy.
  policy=(--set "system.policy=$root/trainer/policies/paper_noisy.policy"
          --set "system.trainer_config=$root/trainer/configs/online_finetune.yaml")
fi
out=${DATRI_OUT:-$root/datri-out/default}
"$build/deploy/launcher/datri-launch" --config "$root/deploy/scenarios/default.yaml" \
  "${policy[@]}" --set "system.output=$out" "$@"
echo
cat "$out/report/report.md"
echo
echo "report: $out/report/report.md (and report.json)"
