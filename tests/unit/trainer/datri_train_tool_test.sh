#!/usr/bin/env bash
# datri-train end to end on a tiny run: a budget of 2 updates, then --resume to 4 updates. The
# resumed run continues the counters of the checkpoint (update 3, 4 and global steps 48, 64
# appended to the same curves.csv, as an uninterrupted 4-update run writes them), re-exports the
# policy, and a bad run file is rejected with the field named. A run with --set trains exactly as
# the run file edited by hand, and a misspelt --set key is rejected with its path.
set -euo pipefail
train="$1"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
export OPENBLAS_NUM_THREADS=1
cat > "$dir/run.yaml" <<'YAML'
env: {curriculum: {pinned_level: 0}, episode_s: 1.0}
trainer: {rollout_length: 16, sequence_length: 8, num_epochs: 1, num_minibatches: 1,
          num_threads: 1}
run: {envs: 4, env_threads: 1, checkpoint_every: 1}
YAML
"$train" --config "$dir/run.yaml" --out "$dir/a" --steps 32 --no-tty > "$dir/a.log" 2>&1
"$train" --config "$dir/run.yaml" --out "$dir/a" --steps 64 --resume "$dir/a/checkpoint.pt" \
  --no-tty > "$dir/a2.log" 2>&1
"$train" --config "$dir/run.yaml" --out "$dir/b" --steps 64 --no-tty > "$dir/b.log" 2>&1
got="$(cut -d, -f1-3 "$dir/a/curves.csv")"
want="$(cut -d, -f1-3 "$dir/b/curves.csv")"
expected=$'update,global_step,env_steps\n1,16,64\n2,32,128\n3,48,192\n4,64,256'
[[ "$want" == "$expected" ]] || { echo "uninterrupted run: got"; echo "$want"; exit 1; }
[[ "$got" == "$expected" ]] || { echo "resumed run: got"; echo "$got"; exit 1; }
# The first two updates are identical up to the resume point (same seed, same config).
[[ "$(sed -n 2,3p "$dir/a/curves.csv" | cut -d, -f5-15)" == \
   "$(sed -n 2,3p "$dir/b/curves.csv" | cut -d, -f5-15)" ]] || { echo "runs diverge before resume"; exit 1; }
for f in policy.datri checkpoint.pt env.yaml train.yaml; do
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
"$train" --config "$dir/run2.yaml" --out "$dir/d" --steps 32 --no-tty > "$dir/d.log" 2>&1
"$train" --config "$dir/run.yaml" --set env.episode_s=2.0 --out "$dir/e" --steps 32 --no-tty \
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
echo "ok"
