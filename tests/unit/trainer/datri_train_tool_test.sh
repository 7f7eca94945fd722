#!/usr/bin/env bash
# datri-train end to end on a tiny run: a budget of 2 updates, then --resume to 4 updates. The
# resumed run continues the counters of the checkpoint (update 3, 4 and global steps 48, 64
# appended to the same curves.csv, as an uninterrupted 4-update run writes them), re-exports the
# policy, and a bad run file is rejected with the field named. A run with --set trains exactly as
# the run file edited by hand, and a misspelt --set key is rejected with its path. --init-policy
# starts the actor from a policy file: after critic-only updates the exported actor evaluates
# exactly as the file it started from (datri-eval, same seed); it cannot be combined with
# --resume, and a file of another shape is rejected with the reason; one of another layout (same
# sizes) is fine-tuned with a warning.
set -euo pipefail
# -h/--help: this header; missing arguments: the header on stderr, exit 2.
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; }
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
[[ $# -ge 1 ]] || { usage >&2; exit 2; }
train="$1"
eval_tool="$(dirname "$train")/datri-eval"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
export OPENBLAS_NUM_THREADS=1
cat > "$dir/run.yaml" <<'YAML'
env: {curriculum: {pinned_level: 0}, episode_s: 1.0}
trainer: {rollout_length: 16, sequence_length: 8, num_epochs: 1, num_minibatches: 1,
          num_threads: 1}
run: {envs: 4, env_threads: 1, checkpoint_every: 1}
YAML
"$train" --config "$dir/run.yaml" --out "$dir/a" --steps 32 --quiet > "$dir/a.log" 2>&1
"$train" --config "$dir/run.yaml" --out "$dir/a" --steps 64 --resume "$dir/a/checkpoint.pt" \
  --quiet > "$dir/a2.log" 2>&1
"$train" --config "$dir/run.yaml" --out "$dir/b" --steps 64 --quiet > "$dir/b.log" 2>&1
got="$(cut -d, -f1-3 "$dir/a/curves.csv")"
want="$(cut -d, -f1-3 "$dir/b/curves.csv")"
expected=$'update,global_step,env_steps\n1,16,64\n2,32,128\n3,48,192\n4,64,256'
[[ "$want" == "$expected" ]] || { echo "uninterrupted run: got"; echo "$want"; exit 1; }
[[ "$got" == "$expected" ]] || { echo "resumed run: got"; echo "$got"; exit 1; }
# The first two updates are identical up to the resume point (same seed, same config).
[[ "$(sed -n 2,3p "$dir/a/curves.csv" | cut -d, -f5-15)" == \
   "$(sed -n 2,3p "$dir/b/curves.csv" | cut -d, -f5-15)" ]] || { echo "runs diverge before resume"; exit 1; }
for f in final.policy checkpoint.pt env.yaml train.yaml; do
  [[ -s "$dir/a/$f" ]] || { echo "missing $f"; exit 1; }
done
grep -q "datri-eval --config" "$dir/a2.log" || { echo "no evaluation command printed"; exit 1; }
printf 'trainer: {sequence_length: 5}\n' > "$dir/bad.yaml"
if "$train" --config "$dir/bad.yaml" --out "$dir/c" > "$dir/bad.log" 2>&1; then
  echo "bad config accepted"; exit 1
fi
grep -q "trainer.sequence_length" "$dir/bad.log" || { cat "$dir/bad.log"; exit 1; }
# --set env.episode_s=2.0 against the same change written into the file.
sed 's/episode_s: 1.0/episode_s: 2.0/' "$dir/run.yaml" > "$dir/run2.yaml"
"$train" --config "$dir/run2.yaml" --out "$dir/d" --steps 32 --quiet > "$dir/d.log" 2>&1
"$train" --config "$dir/run.yaml" --set env.episode_s=2.0 --out "$dir/e" --steps 32 --quiet \
  > "$dir/e.log" 2>&1
[[ "$(cut -d, -f5-15 "$dir/d/curves.csv")" == "$(cut -d, -f5-15 "$dir/e/curves.csv")" ]] || {
  echo "--set run differs from the edited file"; exit 1; }
[[ "$(cut -d, -f5-15 "$dir/d/curves.csv")" != "$(sed -n 1,3p "$dir/b/curves.csv" | cut -d, -f5-15)" ]] || {
  echo "episode_s had no effect"; exit 1; }
grep -q "episode_s: 2" "$dir/e/env.yaml" || { echo "env.yaml lacks the override"; exit 1; }
grep -q -- "--set env.episode_s=2.0" "$dir/e/train.yaml" || { echo "train.yaml lacks the override"; exit 1; }
if "$train" --config "$dir/run.yaml" --set env.spawn.max_pointing_eror_deg=90 --out "$dir/f" \
  > "$dir/f.log" 2>&1; then echo "misspelt --set accepted"; exit 1; fi
grep -q "env.spawn.max_pointing_eror_deg" "$dir/f.log" || { cat "$dir/f.log"; exit 1; }
# --init-policy: two critic-only updates leave the actor as the file had it.
"$train" --config "$dir/run.yaml" --out "$dir/g" --steps 32 --init-policy "$dir/b/final.policy" \
  --set trainer.critic_warmup_updates=2 --quiet > "$dir/g.log" 2>&1 || { cat "$dir/g.log"; exit 1; }
grep -q "fresh critic" "$dir/g.log" || { cat "$dir/g.log"; exit 1; }
grep -q "layout" "$dir/g.log" && { echo "layout warning for the same layout:"; cat "$dir/g.log"; exit 1; }
[[ "$(sed -n 2p "$dir/g/curves.csv" | cut -d, -f1-2)" == "5,16" ]] || {
  echo "init-policy run does not continue the file's version at global step 0:"; cat "$dir/g/curves.csv"; exit 1; }
for p in b g; do
  "$eval_tool" --config "$dir/b/env.yaml" --policy "$dir/$p/final.policy" --name same \
    --episodes 4 --envs 2 --threads 1 --seed 3 -q --json "$dir/$p.json" > /dev/null
done
cmp -s "$dir/b.json" "$dir/g.json" || { echo "critic-only updates changed the actor"; diff "$dir/b.json" "$dir/g.json"; exit 1; }
# Without the warm-up the actor moves (the check above can fail).
"$train" --config "$dir/run.yaml" --out "$dir/h" --steps 32 --init-policy "$dir/b/final.policy" \
  --quiet > "$dir/h.log" 2>&1 || { cat "$dir/h.log"; exit 1; }
cmp -s "$dir/b/final.policy" "$dir/h/final.policy" && { echo "PPO did not move the actor"; exit 1; }
if "$train" --config "$dir/run.yaml" --out "$dir/i" --steps 16 --init-policy "$dir/b/final.policy" \
  --resume "$dir/a/checkpoint.pt" > "$dir/i.log" 2>&1; then echo "--init-policy with --resume accepted"; exit 1; fi
grep -q "excludes" "$dir/i.log" || { cat "$dir/i.log"; exit 1; }
if "$train" --config "$dir/run.yaml" --set trainer.gru_hidden=32 --out "$dir/j" --steps 16 \
  --init-policy "$dir/b/final.policy" > "$dir/j.log" 2>&1; then echo "wrong-shape policy accepted"; exit 1; fi
grep -q "hidden_size differs" "$dir/j.log" || { cat "$dir/j.log"; exit 1; }
# A policy fine-tuned into another layout (same sizes) is allowed, with a warning naming the
# block, and the exported file records the new layout.
"$train" --config "$dir/run.yaml" --out "$dir/k" --steps 16 --init-policy "$dir/b/final.policy" \
  --set env.observation.monocular_fallback=true --quiet > "$dir/k.log" 2>&1 || { cat "$dir/k.log"; exit 1; }
grep -q "observation block .* is triangulation\[5\] in the policy file" "$dir/k.log" || { cat "$dir/k.log"; exit 1; }
grep -q "triangulation_or_monocular" "$dir/k/final.policy" || { echo "exported layout not updated"; exit 1; }
echo "ok"
