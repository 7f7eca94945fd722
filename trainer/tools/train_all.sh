#!/usr/bin/env bash
# Trains and evaluates the paper's five conditions (trainer/configs/*.yaml) under one budget
# each, evaluates the scripted baseline, and writes the Table II comparison (ours beside the
# paper's figures) as Markdown and JSON.
#
#   trainer/tools/train_all.sh [--steps N | --wall S] [--envs N] [--episodes E] [--out DIR]
#                              [--bin DIR] [--fit F] [--threads T] [--conditions "a b ..."]
#                              [--configs DIR] [--set KEY=VALUE ...]
#
#   --steps N      budget per condition in global steps (default 2000); the curriculum is
#                  compressed to end at F x N (--fit, default 0.8)
#   --wall S       budget per condition in seconds instead (the configs' step_scale applies)
#   --envs N       parallel worlds in training (default 1024)
#   --episodes E   evaluation episodes per row, at full curriculum difficulty (default 1000)
#   --bin DIR      directory holding datri-train and datri-eval (default: build/trainer/tools)
#   --out DIR      output directory (default runs/table2): <out>/<condition>/..., table2.md/.json
#   --configs DIR  directory of the <condition>.yaml files (default trainer/configs), e.g. variants
#                  with another env: section; the scripted baseline runs on DIR/noisy.yaml's env
#   --set KEY=VALUE  override one field of every condition's run file (repeatable), e.g.
#                  --set env.spawn.max_pointing_error_deg=90 for Table II with a wide initial
#                  pointing error; env.* keys also reach the scripted baseline's evaluation,
#                  trainer.* and run.* keys (e.g. trainer.concurrent_critic=false) only training
set -euo pipefail
export OPENBLAS_NUM_THREADS=1

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
steps=2000 wall="" envs=1024 episodes=1000 out=runs/table2 bin="$repo/build/trainer/tools"
fit=0.8 threads=0 conditions="noisy clean no_aoi angular_only mlp_stacked"
configs="$repo/trainer/configs"
sets=() env_sets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps="$2"; wall=""; shift 2 ;;
    --wall) wall="$2"; shift 2 ;;
    --envs) envs="$2"; shift 2 ;;
    --episodes) episodes="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --fit) fit="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --conditions) conditions="$2"; shift 2 ;;
    --configs) configs="$2"; shift 2 ;;
    --set) sets+=(--set "$2")
      if [[ "$2" == env.* ]]; then env_sets+=(--set "$2"); fi
      shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "train_all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for tool in datri-train datri-eval; do
  [[ -x "$bin/$tool" ]] || { echo "train_all.sh: $bin/$tool not found (use --bin)" >&2; exit 2; }
done
mkdir -p "$out"

if [[ -n "$wall" ]]; then budget=(--wall "$wall" --steps 0); else
  budget=(--steps "$steps" --wall 0 --curriculum-fit "$fit"); fi

rows=()
for c in $conditions; do
  cfg="$configs/$c.yaml"
  [[ -f "$cfg" ]] || { echo "train_all.sh: no config $cfg" >&2; exit 2; }
  mkdir -p "$out/$c"
  echo "=== $c: training (${budget[*]}, $envs worlds)"
  "$bin/datri-train" --config "$cfg" --out "$out/$c" --envs "$envs" --threads "$threads" \
    "${budget[@]}" ${sets[@]+"${sets[@]}"} --quiet 2>&1 | tee "$out/$c/train.log" | grep -E "stopped|error" || true
  [[ -f "$out/$c/final.policy" ]] || { echo "train_all.sh: $c produced no policy" >&2; exit 1; }
  echo "=== $c: evaluating ($episodes episodes at full difficulty)"
  "$bin/datri-eval" --config "$out/$c/env.yaml" --policy "$out/$c/final.policy" --name "$c" \
    --episodes "$episodes" --threads "$threads" --quiet --json "$out/$c/eval.json" \
    > "$out/$c/eval.md"
  rows+=("$out/$c/eval.json")
done
echo "=== scripted baseline"
"$bin/datri-eval" --config "$configs/noisy.yaml" ${env_sets[@]+"${env_sets[@]}"} --policy scripted --name scripted \
  --episodes "$episodes" --threads "$threads" --quiet --json "$out/scripted.json" > /dev/null
rows+=("$out/scripted.json")
"$bin/datri-eval" --table "${rows[@]}" --markdown "$out/table2.md" --json "$out/table2.json"
echo "wrote $out/table2.md and $out/table2.json"
