#!/usr/bin/env bash
# train_all.sh end to end on a tiny budget for one condition: it trains, evaluates the trained
# row and the scripted baseline, writes the comparison, and --set reaches both the training run
# (its env.yaml) and the baseline (an impossible value makes the baseline's datri-eval fail),
# while a trainer.* override reaches the training only.
set -euo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 2 ]] || { usage >&2; exit 2; }
script="$1" bin="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
"$script" --bin "$bin" --steps 16 --envs 4 --episodes 2 --threads 1 --conditions noisy \
  --set env.spawn.max_pointing_error_deg=90 --set trainer.concurrent_critic=false \
  --out "$dir/t" > "$dir/log" 2>&1 || {
  cat "$dir/log"; exit 1; }
for f in table2.md table2.json scripted.json noisy/eval.json noisy/final.policy; do
  [[ -s "$dir/t/$f" ]] || { echo "missing $f"; cat "$dir/log"; exit 1; }
done
grep -q "max_pointing_error_deg: 90" "$dir/t/noisy/env.yaml" || { echo "override not in env.yaml"; exit 1; }
grep -q "trainer.concurrent_critic=false" "$dir/t/noisy/train.yaml" || { echo "trainer override not recorded"; exit 1; }
grep -q "| noisy | 2 |" "$dir/t/table2.md" || { cat "$dir/t/table2.md"; exit 1; }
grep -q "| scripted | 2 |" "$dir/t/table2.md" || { cat "$dir/t/table2.md"; exit 1; }
# The baseline gets the overrides too: a value out of range must stop the script there.
if "$script" --bin "$bin" --steps 16 --envs 4 --episodes 2 --threads 1 --conditions "" \
  --set env.spawn.max_pointing_error_deg=-5 --out "$dir/u" > "$dir/log2" 2>&1; then
  echo "out-of-range override accepted"; cat "$dir/log2"; exit 1
fi
grep -q "spawn.max_pointing_error_deg" "$dir/log2" || { cat "$dir/log2"; exit 1; }
"$script" --bogus > /dev/null 2>&1 && { echo "unknown argument accepted"; exit 1; }
echo "ok"
