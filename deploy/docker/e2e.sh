#!/usr/bin/env bash
# End-to-end container test: builds the datri image and runs a scenario with docker compose on a
# private Docker daemon, then checks the estimator's metrics report.
#
#   deploy/docker/e2e.sh [--scenario NAME] [--direct] [--torch] [--training] [--keep]
#                        [--cache-layers] [--reuse-image]
#   deploy/docker/e2e.sh --print-mirror
#
#   --scenario NAME  scenario in deploy/scenarios (default: smoke; needs env.num_agents: 2)
#   --direct         network: direct (docker-compose.direct.yml: no channel service)
#   --torch          also build the torch image (Dockerfile target runtime-torch: libtorch and
#                    datri-trainer) after the default one (target runtime)
#   --training       online training in containers: implies --torch, starts the compose profile
#                    `training` (the trainer service), scenario smoke_training unless --scenario
#                    names another with system.online_training; checks that the trainer updated
#                    after every episode and that the agents applied a version it pushed
#   --keep           keep the temporary folder (daemon log, container logs, reports)
#   --cache-layers   keep the daemon's data root (image layers) in the cache folder between runs
#                    so a rerun only rebuilds what changed (default: everything is removed)
#   --reuse-image    with --cache-layers: run the image a previous run left, without building
#   --compose-file F another compose override file on top (repeatable)
#   --print-mirror   print the Debian mirror the base image would be made from and exit (needs
#                    neither root nor docker): the first bookworm archive named in the apt sources
#                    under ${DATRI_APT_ETC:-/etc/apt} (one-line sources.list, *.list, deb822
#                    *.sources), else http://deb.debian.org/debian
#
# Exit status: 0 pass, 1 failure, 77 skipped (not root, or a tool is missing).
# Needs root, dockerd, docker, docker compose (v2 plugin) or docker-compose, and, the first time,
# debootstrap. No image registry is needed: the Debian 12 base image is made with debootstrap
# from the host's Debian mirror and `docker import`ed; its tarball is cached in
# ${DATRI_E2E_CACHE:-~/.cache/datri-e2e}. Everything this script starts (its own dockerd with its
# own data root, exec root, pidfile and socket; the compose network; images; temporary folders;
# one iptables ACCEPT rule for its bridge) is removed on exit, and nothing else is touched.
# The daemon runs with --iptables=false --ip-forward=false --bridge=none: no NAT, no host
# firewall changes; the image build uses the host network.
set -euo pipefail

# The host's Debian mirror (see --print-mirror). Only the files that exist are read: a host with
# deb822 sources only has no sources.list, and a missing file must not end the script.
debian_mirror() {
  local etc=${DATRI_APT_ETC:-/etc/apt} f mirror= files=()
  for f in "$etc/sources.list" "$etc"/sources.list.d/*.list "$etc"/sources.list.d/*.sources; do
    [[ -f $f && -r $f ]] && files+=("$f")
  done
  if (( ${#files[@]} )); then
    mirror=$(awk '$1=="URIs:" && $2 ~ /\/debian\/?$/ {print $2; exit}
      $1=="deb" && $0 ~ / bookworm / {for(i=2;i<=NF;i++) if ($i ~ /^https?:.*\/debian\/?$/) {print $i; exit}}' "${files[@]}")
  fi
  echo "${mirror:-http://deb.debian.org/debian}"
}

main() {

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
here=$root/deploy/docker
scenario= direct=0 torch=OFF training=0 keep=0 cache_layers=0 reuse=0 extra_compose=()
while (( $# )); do
  case $1 in
    --scenario) scenario=${2:?--scenario needs a name}; shift ;;
    --direct) direct=1 ;;
    --torch) torch=ON ;;
    --training) training=1 torch=ON ;;
    --keep) keep=1 ;;
    --cache-layers) cache_layers=1 ;;
    --reuse-image) reuse=1 ;;
    --compose-file) extra_compose+=("${2:?--compose-file needs a file}"); shift ;;
    --print-mirror) debian_mirror; exit 0 ;;
    -h|--help) sed -n "2,/^set -euo/p" "$0" | sed "$ d"; exit 0 ;;
    *) echo "e2e.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

[[ -n $scenario ]] || { scenario=smoke; (( training )) && scenario=smoke_training; }
t0=$SECONDS
step() { printf '\n[e2e %4ds] == %s\n' $((SECONDS - t0)) "$*"; }
info() { printf '[e2e %4ds]    %s\n' $((SECONDS - t0)) "$*"; }
fail() { printf '[e2e %4ds] FAIL: %s\n' $((SECONDS - t0)) "$*" >&2; exit 1; }
# A missing prerequisite is a skip (exit 77, ctest SKIP_RETURN_CODE), not a failure.
skip() { printf '[e2e] SKIP: %s\n' "$*" >&2; exit 77; }

# ---- Prerequisites.
[[ $(id -u) -eq 0 ]] || skip "needs root (starts its own dockerd)"
for c in dockerd docker git; do command -v $c >/dev/null || skip "'$c' not found (apt-get install docker.io git)"; done
scenario_file=$root/deploy/scenarios/$scenario.yaml
[[ -r $scenario_file ]] || fail "no scenario '$scenario' ($scenario_file)"
# The expected number of episodes: system.episodes of the scenario (default 3).
episodes=$(awk '/^system:/{s=1; next} /^[^ #]/{s=0} s && $1=="episodes:"{print $2}' "$scenario_file")
episodes=${episodes:-3}

# The compose front end: the v2 plugin or docker-compose 1.x.
if docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
elif command -v docker-compose >/dev/null; then
  compose_cmd=(docker-compose)
else
  skip "neither 'docker compose' nor 'docker-compose' found (apt-get install docker-compose)"
fi
cache=${DATRI_E2E_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/datri-e2e}
mkdir -p "$cache"
work=$(mktemp -d /tmp/datri-docker-e2e.XXXXXX)
data_root=$work/data
(( cache_layers )) && data_root=$cache/docker-data
sock=$work/docker.sock
export DOCKER_HOST=unix://$sock
project=datri-e2e-$$
image=datri:e2e-$$
torch_image=datri-torch:e2e-$$
base_image=datri/debian:bookworm-e2e-$$
# Stable names when the layers are kept, so the next run's build hits the cache.
(( cache_layers )) && image=datri:e2e torch_image=datri-torch:e2e base_image=datri/debian:bookworm-e2e
dockerd_pid=
bridge=
fw_rule=0
compose_up=0

compose_files=(-f "$here/docker-compose.yml")
(( direct )) && compose_files+=(-f "$here/docker-compose.direct.yml")
for f in "${extra_compose[@]}"; do compose_files+=(-f "$(realpath "$f")"); done
profiles=
(( training )) && profiles=training
compose() {
  COMPOSE_PROFILES=$profiles DATRI_IMAGE=$image DATRI_TORCH_IMAGE=$torch_image \
    DATRI_SCENARIO=$scenario DATRI_REPORTS=$work/reports \
    COMPOSE_PROJECT_NAME=$project "${compose_cmd[@]}" "${compose_files[@]}" "$@"
}

cleanup() {
  local rc=$?
  set +e
  step "teardown"
  if (( compose_up )); then
    compose down -v --remove-orphans >"$work/compose-down.log" 2>&1 && info "compose project removed"
  fi
  if (( fw_rule )); then
    iptables -D FORWARD -i "$bridge" -o "$bridge" -j ACCEPT && info "iptables rule for $bridge removed"
  fi
  if [[ -n $dockerd_pid ]] && kill -0 "$dockerd_pid" 2>/dev/null; then
    if (( ! cache_layers )); then
      docker rmi -f "$image" "$torch_image" "$base_image" >/dev/null 2>&1 && info "images removed"
    fi
    kill "$dockerd_pid"
    for _ in $(seq 1 30); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 1; done
    kill -0 "$dockerd_pid" 2>/dev/null && { kill -9 "$dockerd_pid"; sleep 1; }
    info "dockerd ($dockerd_pid) stopped"
  fi
  # Mounts the daemon may have left under our folders (innermost first).
  for d in "$work" "$data_root"; do
    awk -v d="$d" '$2 ~ "^"d {print $2}' /proc/mounts | sort -r | while read -r m; do umount -l "$m"; done
  done
  if (( keep )); then
    info "kept $work"
  else
    rm -rf "$work"
  fi
  if (( rc == 0 )); then
    printf '[e2e %4ds] PASS\n' $((SECONDS - t0))
  else
    printf '[e2e %4ds] FAILED (exit %d)\n' $((SECONDS - t0)) "$rc" >&2
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- 1. Private Docker daemon.
step "starting dockerd (data root $data_root, socket $sock)"
mkdir -p "$data_root" "$work/exec" "$work/reports"
dockerd --data-root "$data_root" --exec-root "$work/exec" --pidfile "$work/dockerd.pid" \
  -H "unix://$sock" --bridge=none --iptables=false --ip-forward=false --ip-masq=false \
  --default-address-pool base=10.213.0.0/16,size=24 >"$work/dockerd.log" 2>&1 &
dockerd_pid=$!
for _ in $(seq 1 60); do
  docker version >/dev/null 2>&1 && break
  kill -0 "$dockerd_pid" 2>/dev/null || { tail -20 "$work/dockerd.log" >&2; fail "dockerd exited"; }
  sleep 1
done
docker version >/dev/null 2>&1 || { tail -20 "$work/dockerd.log" >&2; fail "dockerd did not answer in 60 s"; }
info "dockerd $(docker version -f '{{.Server.Version}}') up, pid $dockerd_pid; compose: ${compose_cmd[*]}"

# ---- 2. Debian 12 base image (debootstrap, cached tarball, docker import).
rootfs_tar=$cache/debian-bookworm-rootfs.tar
if [[ ! -s $rootfs_tar ]]; then
  step "making the Debian 12 base image with debootstrap (cached in $rootfs_tar)"
  command -v debootstrap >/dev/null || skip "'debootstrap' not found (apt-get install debootstrap)"
  mirror=$(debian_mirror)
  info "mirror $mirror"
  debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log" >&2; fail "debootstrap failed"; }
  security=${mirror%/debian}/debian-security
  [[ $mirror == */debian ]] || security=http://deb.debian.org/debian-security
  cat >"$work/rootfs/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
  rm -rf "$work/rootfs/var/cache/apt/archives/"*.deb "$work/rootfs/var/lib/apt/lists/"*
  tar -C "$work/rootfs" --numeric-owner -cf "$rootfs_tar.tmp" .
  mv "$rootfs_tar.tmp" "$rootfs_tar"
  rm -rf "$work/rootfs"
else
  step "base image from the cached $rootfs_tar"
fi
if (( cache_layers )) && docker image inspect "$base_image" >/dev/null 2>&1; then
  info "$base_image already in the kept data root"
else
  docker import "$rootfs_tar" "$base_image" >/dev/null
  info "imported $base_image"
fi

# ---- 3. Image build (context: the repository's files that git does not ignore).
# build_image TARGET TAG: one Dockerfile target; the second target reuses the first's layers.
build_image() {
  local target=$1 tag=$2 tb=$SECONDS build_pid
  step "building $tag (target $target; log $work/build-$target.log)"
  DOCKER_BUILDKIT=0 docker build --network host -f deploy/docker/Dockerfile --target "$target" \
    -t "$tag" --build-arg BASE_IMAGE="$base_image" --build-arg DATRI_JOBS="${DATRI_JOBS:-}" - \
    <"$work/context.tar" >"$work/build-$target.log" 2>&1 &
  build_pid=$!
  while kill -0 $build_pid 2>/dev/null; do
    sleep 30
    kill -0 $build_pid 2>/dev/null && info "building... $(grep -E '^Step [0-9]+/[0-9]+|^\[[0-9]+/[0-9]+\]' "$work/build-$target.log" | tail -n1 | cut -c1-100)"
  done
  wait $build_pid || { tail -40 "$work/build-$target.log" >&2; fail "image build failed ($target)"; }
  grep '^collect:' "$work/build-$target.log" | while read -r l; do info "$l"; done
  info "built in $((SECONDS - tb)) s: $tag $(docker image ls "$tag" --format '{{.Size}}')"
}
targets=(runtime)
if [[ $torch == ON ]]; then targets+=(runtime-torch); fi
have_images=1
for t in "${targets[@]}"; do
  tag=$image; [[ $t == runtime-torch ]] && tag=$torch_image
  docker image inspect "$tag" >/dev/null 2>&1 || have_images=0
done
if (( reuse )) && (( cache_layers )) && (( have_images )); then
  step "reusing ${targets[*]} images from the kept data root (no build)"
else
  (cd "$root" && git ls-files -z --cached --others --exclude-standard |
    tar --null -T - --ignore-failed-read -cf "$work/context.tar" 2>/dev/null) || true
  [[ -s $work/context.tar ]] || fail "could not pack the build context"
  build_image runtime "$image"
  if [[ $torch == ON ]]; then build_image runtime-torch "$torch_image"; fi
fi

# ---- 4. Run the scenario.
step "running scenario '$scenario' ($((direct)) = direct network; $episodes episodes)"
compose_up=1
compose up --no-build --no-start >"$work/compose-up.log" 2>&1 || { cat "$work/compose-up.log" >&2; fail "compose create failed"; }
net_id=$(docker network ls -q --filter "label=com.docker.compose.project=$project" | head -n1)
[[ -n $net_id ]] || fail "compose created no network"
info "network $(docker network inspect -f '{{.Name}} driver={{.Driver}} internal={{.Internal}} subnet={{range .IPAM.Config}}{{.Subnet}}{{end}}' "$net_id")"
# With br_netfilter loaded, bridged frames traverse the host's FORWARD chain; the daemon does
# not manage iptables here, so accept traffic within this one bridge.
bridge=br-${net_id:0:12}
if iptables -I FORWARD -i "$bridge" -o "$bridge" -j ACCEPT 2>/dev/null; then fw_rule=1; fi
compose start >>"$work/compose-up.log" 2>&1 || { cat "$work/compose-up.log" >&2; fail "compose start failed"; }
# Service -> container of this project (profiles that are off have none).
declare -A cids
while read -r c s; do cids[$s]=$c; done < <(docker ps -a --filter "label=com.docker.compose.project=$project" \
  --format '{{.ID}} {{.Label "com.docker.compose.service"}}')
services=("${!cids[@]}")
cid() { echo "${cids[$1]}"; }
estimator_cid=${cids[estimator]:-}
[[ -n $estimator_cid ]] || fail "no estimator container"
for s in "${services[@]}"; do
  info "$s: $(docker inspect -f '{{range .NetworkSettings.Networks}}{{.IPAddress}}{{end}} {{.State.Status}}' "$(cid "$s")")"
done

limit=${DATRI_E2E_RUN_TIMEOUT:-600}
tr=$SECONDS
while [[ $(docker inspect -f '{{.State.Running}}' "$estimator_cid") == true ]]; do
  (( SECONDS - tr < limit )) || { compose logs --no-color >"$work/compose.log" 2>&1; tail -60 "$work/compose.log" >&2; fail "estimator still running after $limit s"; }
  sleep 2
done
# The others finish their last episode and exit too; give them a moment.
for _ in $(seq 1 30); do
  running=0
  for s in "${services[@]}"; do
    [[ $(docker inspect -f '{{.State.Running}}' "$(cid "$s")") == true ]] && running=1
  done
  (( running )) || break
  sleep 1
done
compose logs --no-color >"$work/compose.log" 2>&1 || true
info "run took $((SECONDS - tr)) s"
bad=0
for s in "${services[@]}"; do
  code=$(docker inspect -f '{{.State.ExitCode}} running={{.State.Running}}' "$(cid "$s")")
  info "$s exit $code"
  [[ $code == "0 running=false" ]] || bad=1
done
grep -E 'estimator: episode|DDS |discovery:|ended after' "$work/compose.log" | sed 's/^/             /' | head -20
(( bad == 0 )) || { tail -60 "$work/compose.log" >&2; fail "a service did not exit 0"; }

# ---- 5. Check the report.
step "checking $work/reports/metrics.json"
metrics=$work/reports/metrics.json
[[ -s $metrics ]] || { ls -la "$work/reports" >&2; fail "no metrics.json"; }
if command -v python3 >/dev/null; then
  python3 - "$metrics" "$episodes" <<'EOF' || fail "metrics check failed"
import json, math, sys
m = json.load(open(sys.argv[1]))
want = int(sys.argv[2])
eps = m["episodes"]
assert len(eps) == want, f"{len(eps)} episodes in the report, expected {want}"
assert m["aggregate"]["episodes"] == want, "aggregate episode count"
for e in eps:
    assert e["steps"] > 0, f"episode {e['episode_id']}: no steps scored"
    assert e["visible_steps"] > 0, f"episode {e['episode_id']}: target never visible"
    assert e["valid_steps"] > 0, f"episode {e['episode_id']}: no valid triangulation"
    assert not e["has_rmse"] or math.isfinite(e["rmse_m"]), "rmse not finite"
    print(f"             episode {e['episode_id']}: steps {e['steps']} valid {e['tri_valid_pct']:.1f}% "
          f"visible {e['visibility_pct']:.1f}% rmse {e['rmse_m']:.3f} m")
EOF
else
  n=$(grep -c '"episode_id"' "$metrics")
  [[ $n -eq $episodes ]] || fail "$n episodes in the report, expected $episodes"
fi
if (( training )); then
  step "checking online training ($work/reports/trainer)"
  progress=$work/reports/trainer/progress.jsonl
  [[ -n ${cids[trainer]:-} ]] || fail "no trainer container (compose profile 'training')"
  [[ -s $progress ]] || { ls -la "$work/reports/trainer" >&2; fail "the trainer wrote no progress.jsonl"; }
  [[ -s $work/reports/trainer/checkpoint.pt && -s $work/reports/trainer/latest.policy ]] ||
    fail "the trainer wrote no checkpoint.pt / latest.policy"
  grep -Eq "applied policy version [1-9]" "$work/compose.log" || fail "no agent applied a pushed policy version"
  grep -E "applied policy version" "$work/compose.log" | sed 's/^/             /' | head -6
  python3 - "$progress" "$episodes" <<'EOF' || fail "trainer progress check failed"
import json, math, sys
ups = [json.loads(l) for l in open(sys.argv[1])]
want = int(sys.argv[2])
# One update per episode, versions counting on from the starting policy's version.
vs = [u["version"] for u in ups]
assert len(vs) == want and vs == list(range(vs[0], vs[0] + want)), vs
for u in ups:
    for k in ("policy_loss", "value_loss", "entropy", "approx_kl"):
        assert math.isfinite(u[k]), (k, u)
    assert u["sequences"] >= 2 and u["steps"] > 0, u
later = [v for u in ups[1:] for v in u["behaviour_versions"]]
assert max(later) >= 1, f"the agents never acted with pushed weights: {later}"
print("             updates (version, behaviour versions, steps):",
      [(u["version"], u["behaviour_versions"], u["steps"]) for u in ups])
EOF
fi
info "report: $(cd "$work/reports" && echo *)"
if (( keep )); then cp "$metrics" "$work/metrics.json"; fi
}
main "$@"
