#!/usr/bin/env bash
# The main command on a fresh Debian 12 machine: install dependencies, build, then run the default
# scenario deploy/scenarios/default.yaml with datri-launch (2 agents, emulated channel at the
# project defaults, the shipped residual policy trainer/policies/paper_noisy_residual.policy
# fine-tuned online), print the metrics table and where the report and its figures are.
# Extra arguments go to datri-launch (e.g. --dds cyclonedds, --set system.episodes=5).
set -euo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${DATRI_BUILD_DIR:-$root/build}
out=${DATRI_OUT:-$root/datri-out/default}
"$build/deploy/launcher/datri-launch" --config "$root/deploy/scenarios/default.yaml" \
  --set "system.output=$out" "$@"
echo
cat "$out/report/report.md"
echo
echo "report: $out/report/report.md (and report.json)"
if compgen -G "$out/report/figures/*" >/dev/null; then
  echo "figures: $out/report/figures/ ($(cd "$out/report/figures" && echo *))"
else
  echo "figures: none (see the warning above; datri-plot needs gnuplot: apt-get install gnuplot-nox)"
fi
