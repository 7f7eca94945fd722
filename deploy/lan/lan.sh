#!/usr/bin/env bash
# datri on an emulated LAN of Linux network namespaces (one namespace per host, veth pairs to a
# bridge that lives in its own namespace; nothing touches the host's real interfaces).
#
#   lan.sh up [-n AGENTS] [--no-multicast]   build the LAN (hosts: te = target + estimator,
#                                            ch = channel, a0..aN-1 = agents)
#   lan.sh down                              remove everything lan.sh created
#   lan.sh status                            hosts, addresses, reachability
#   lan.sh exec HOST CMD...                  run a command on a host (te, ch, a0, ...)
#   lan.sh peer-test [-d VENDOR|mixed] [-D DISCOVERY]
#                                            every topic, publisher on a0, subscriber on te
#   lan.sh run SCENARIO [options]            one distributed run on the LAN (needs `up`)
#   lan.sh loopback SCENARIO [options]       the same run on one host (127.0.0.1, own namespace)
#   lan.sh check SCENARIO [options]          up + loopback run + LAN run + metrics comparison
#   lan.sh compare SCENARIO [options]        up + network:direct with kernel loss on the agents'
#                                            links vs network:emulated with the same loss in
#                                            datri-channel; writes OUT/report.md
# Options of run/loopback/check/compare:
#   -d fastdds|cyclonedds|mixed   DDS vendor (mixed: fastdds on te and a1, a3.., cyclonedds on ch
#                                 and a0, a2..)                                [fastdds]
#   -D builtin|multicast|unicast|server
#                                 discovery: built-in bus config on the host address (multicast),
#                                 deploy/dds/*_multicast.xml, *_unicast.xml (peer list), or the
#                                 Fast DDS discovery server (the estimator serves)  [multicast]
#   -n AGENTS                     number of agents (also passed as env.num_agents)     [2]
#   -o OUT                        output folder                  [./datri-lan-out]
#   -l LOSS                       (run) drop probability on the agents' egress via iptables [0]
#   -t TOL                        (check) tolerance factor, see README               [1]
#   --set key=value               scenario override, passed to every process (repeatable)
# Environment: DATRI_BUILD_DIR (build tree, default <repo>/build), DATRI_LAN_PREFIX (namespace
# prefix, default datri-lan), DATRI_LAN_NET (first three octets, default 10.77.0).
# Needs root, iproute2 (ip netns) and, for -l, iptables with the statistic match.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${DATRI_BUILD_DIR:-$root/build}
prefix=${DATRI_LAN_PREFIX:-datri-lan}
net=${DATRI_LAN_NET:-10.77.0}
state_dir=/run/$prefix
dds_dir=$root/deploy/dds

die() { echo "lan.sh: $*" >&2; exit 1; }
log() { echo "[lan] $*" >&2; }
usage() { sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$0"; exit "${1:-0}"; }

# ---------------------------------------------------------------------------------------------
# Hosts and addresses
host_ns() { echo "$prefix-$1"; }
host_addr() {
  case $1 in
    te) echo "$net.10" ;; ch) echo "$net.11" ;; tr) echo "$net.12" ;;
    a*) echo "$net.$((20 + ${1#a}))" ;; *) die "unknown host '$1'" ;;
  esac
}
lan_hosts() { cat "$state_dir/hosts" 2>/dev/null || true; }
br_ns() { echo "$prefix-br"; }

need_root() {
  [[ $(id -u) -eq 0 ]] || die "needs root (network namespaces)"
  command -v ip >/dev/null || die "iproute2 (ip) not found"
}

cmd_up() {
  local n=2 mcast=1
  while [[ $# -gt 0 ]]; do
    case $1 in -n) n=$2; shift 2 ;; --no-multicast) mcast=0; shift ;; *) die "up: unknown '$1'" ;; esac
  done
  need_root
  [[ -e $state_dir/hosts ]] && die "a LAN '$prefix' is up already (lan.sh down first)"
  mkdir -p "$state_dir"
  local hosts=(te ch) i
  for ((i = 0; i < n; ++i)); do hosts+=("a$i"); done
  : > "$state_dir/hosts"
  ip netns add "$(br_ns)"
  echo br > "$state_dir/created"
  ip -n "$(br_ns)" link set lo up
  # The switch. Snooping off: with no IGMP querier on this LAN, flood multicast to every port.
  ip -n "$(br_ns)" link add br0 type bridge mcast_snooping 0
  ip -n "$(br_ns)" link set br0 up
  local h ns tmp
  for h in "${hosts[@]}"; do
    ns=$(host_ns "$h")
    ip netns add "$ns"
    echo "$h" >> "$state_dir/hosts"
    tmp="dl$$${h}"
    ip link add "${tmp}x" type veth peer name "${tmp}y"
    ip link set "${tmp}x" netns "$ns"
    ip link set "${tmp}y" netns "$(br_ns)"
    ip -n "$ns" link set "${tmp}x" name eth0
    ip -n "$(br_ns)" link set "${tmp}y" name "p-$h"
    ip -n "$(br_ns)" link set "p-$h" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$(host_addr "$h")/24" dev eth0
    if ((mcast)); then
      ip -n "$ns" link set eth0 multicast on
      ip -n "$ns" link set eth0 up
      # No default route in the namespace: multicast needs an explicit route to leave eth0.
      ip -n "$ns" route add 224.0.0.0/4 dev eth0
    else
      ip -n "$ns" link set eth0 multicast off
      ip -n "$ns" link set eth0 up
    fi
  done
  echo "$mcast" > "$state_dir/multicast"
  log "LAN $prefix up: ${hosts[*]} on $net.0/24 (multicast $([[ $mcast == 1 ]] && echo on || echo off))"
}

cmd_down() {
  need_root
  local h
  for h in $(lan_hosts) lo; do
    ip netns del "$(host_ns "$h")" 2>/dev/null || true
  done
  ip netns del "$(br_ns)" 2>/dev/null || true
  rm -rf "$state_dir"
}

cmd_status() {
  local h
  for h in $(lan_hosts); do
    printf '%-4s %-12s %s\n' "$h" "$(host_addr "$h")" \
      "$(ip netns exec "$(host_ns "$h")" ping -c1 -W1 "$(host_addr te)" >/dev/null 2>&1 && echo reaches-te || echo NO-ROUTE)"
  done
}

cmd_exec() {
  local h=$1; shift
  ip netns exec "$(host_ns "$h")" "$@"
}

# ---------------------------------------------------------------------------------------------
# DDS settings of one process on one host: prints "VAR=value" words for env(1).
# $1 host, $2 vendor, $3 discovery, $4 role (server|client for -D server), $5 out dir
dds_env() {
  local h=$1 vendor=$2 disc=$3 role=$4 out=$5 addr peers="" tmpl="" f
  addr=$(host_addr "$h")
  local hh
  for hh in $(lan_hosts); do peers+="${peers:+,}$(host_addr "$hh")"; done
  echo "DATRI_DDS=$vendor"
  # Fast DDS 2.9: the bus's XML-profile path does not apply the participant profile (see
  # README, "Known problems"), so Fast DDS runs use the equivalent built-in settings: interface
  # (multicast discovery) and, for unicast, the peer list. The XML profiles are for a bus that
  # applies them.
  if [[ $vendor == fastdds && $disc != server && ${DATRI_LAN_FASTDDS_XML:-0} != 1 ]]; then
    echo "DATRI_DDS_INTERFACE=$addr"
    [[ $disc == unicast ]] && echo "DATRI_DDS_PEERS=$peers"
    return 0
  fi
  case $disc in
    builtin) echo "DATRI_DDS_INTERFACE=$addr" ;;
    multicast) tmpl=${vendor}_multicast.xml ;;
    unicast) tmpl=${vendor}_unicast.xml ;;
    server)
      [[ $vendor == fastdds ]] || die "discovery server is Fast DDS only (host $h uses $vendor)"
      tmpl=fastdds_ds_$role.xml ;;
    *) die "unknown discovery '$disc'" ;;
  esac
  if [[ -n $tmpl ]]; then
    f=$out/profiles/$h-$vendor-$disc-$role.xml
    mkdir -p "$out/profiles"
    "$dds_dir/render.sh" "$dds_dir/$tmpl" -a "$addr" -p "$peers" -s "$(host_addr te)" -o "$f"
    echo "DATRI_DDS_PROFILE=$f"
  fi
}

vendor_of() {  # $1 host, $2 vendor option
  if [[ $2 != mixed ]]; then echo "$2"; return; fi
  case $1 in
    te) echo fastdds ;; ch) echo cyclonedds ;;
    a*) if (( ${1#a} % 2 == 0 )); then echo cyclonedds; else echo fastdds; fi ;;
  esac
}

bin() {
  local p
  case $1 in
    datri-target) p=target/node/datri-target ;; datri-agent) p=agents/node/datri-agent ;;
    datri-channel) p=channel/node/datri-channel ;; datri-estimator) p=estimator/node/datri-estimator ;;
    datri_lan_peer) p=tests/e2e/datri_lan_peer ;; datri_lan_probe) p=tests/e2e/datri_lan_probe ;;
  esac
  [[ -x $build/$p ]] || die "$build/$p not built (set DATRI_BUILD_DIR)"
  echo "$build/$p"
}

# ---------------------------------------------------------------------------------------------
cmd_peer_test() {
  local vendor=fastdds disc=multicast out timeout_ms=20000
  out=$(mktemp -d /tmp/datri-lan-peer.XXXXXX)
  while [[ $# -gt 0 ]]; do
    case $1 in -d) vendor=$2; shift 2 ;; -D) disc=$2; shift 2 ;; -T) timeout_ms=$2; shift 2 ;;
      *) die "peer-test: unknown '$1'" ;; esac
  done
  need_root
  local pv sv peer
  peer=$(bin datri_lan_peer)
  pv=$(vendor_of a0 "$vendor"); sv=$(vendor_of te "$vendor")
  [[ $vendor == mixed ]] && { pv=cyclonedds; sv=fastdds; }
  local sub_role=client pub_role=client
  [[ $disc == server ]] && sub_role=server
  # shellcheck disable=SC2046
  ip netns exec "$(host_ns a0)" env $(dds_env a0 "$pv" "$disc" "$pub_role" "$out") DATRI_DDS_DOMAIN=7 \
    "$peer" pub "$timeout_ms" > "$out/pub.log" 2>&1 &
  local pub_pid=$!
  local rc=0
  # shellcheck disable=SC2046
  ip netns exec "$(host_ns te)" env $(dds_env te "$sv" "$disc" "$sub_role" "$out") DATRI_DDS_DOMAIN=7 \
    "$peer" sub "$timeout_ms" > "$out/sub.log" 2>&1 || rc=$?
  kill "$pub_pid" 2>/dev/null || true
  wait "$pub_pid" 2>/dev/null || true
  log "peer-test pub=$pv@a0 sub=$sv@te discovery=$disc: $([[ $rc == 0 ]] && echo PASS || echo "FAIL rc=$rc")"
  [[ $rc == 0 ]] || cat "$out/sub.log" "$out/pub.log" >&2
  rm -rf "$out"
  return "$rc"
}

# ---------------------------------------------------------------------------------------------
# One distributed run. Globals set by parse_run_opts.
parse_run_opts() {
  scenario=$1; shift
  [[ -r $scenario ]] || die "cannot read scenario '$scenario'"
  scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
  vendor=fastdds disc=multicast agents=2 out=$PWD/datri-lan-out loss=0 tol=1 sets=()
  while [[ $# -gt 0 ]]; do
    case $1 in
      -d) vendor=$2; shift 2 ;; -D) disc=$2; shift 2 ;; -n) agents=$2; shift 2 ;;
      -o) out=$2; shift 2 ;; -l) loss=$2; shift 2 ;; -t) tol=$2; shift 2 ;;
      --set) sets+=("--set" "$2"); shift 2 ;;
      *) die "unknown option '$1'" ;;
    esac
  done
  mkdir -p "$out"; out=$(cd "$out" && pwd)
}

network_of_run() {  # the effective system.network (last --set wins, else the scenario file)
  local n="" i
  for ((i = 0; i < ${#sets[@]}; ++i)); do
    [[ ${sets[i]} == system.network=* ]] && n=${sets[i]#system.network=}
  done
  if [[ -z $n ]]; then
    n=$(awk '/^system:/{s=1;next} /^[^ #]/{s=0} s && $1=="network:"{print $2}' "$scenario")
  fi
  echo "${n:-emulated}"
}

time_scale_of_run() {
  local n="" i
  for ((i = 0; i < ${#sets[@]}; ++i)); do
    [[ ${sets[i]} == system.time_scale=* ]] && n=${sets[i]#system.time_scale=}
  done
  [[ -z $n ]] && n=$(awk '/^system:/{s=1;next} /^[^ #]/{s=0} s && $1=="time_scale:"{print $2}' "$scenario")
  echo "${n:-1}"
}

# run_system MODE(lan|loopback) RUNDIR [probe]
run_system() {
  local mode=$1 dir=$2 probe=${3:-}
  mkdir -p "$dir"
  rm -f "$dir"/*.log "$dir"/metrics.json "$dir"/channel.json
  local network ts
  network=$(network_of_run); ts=$(time_scale_of_run)
  local common=(--config "$scenario" --set "env.num_agents=$agents" --set "system.output=$dir"
                --set "system.domain_id=77" "${sets[@]}")
  local pids=() names=()
  start() {  # host process-name role cmd...
    local h=$1 name=$2 role=$3; shift 3
    local ns v envs
    v=$(vendor_of "$h" "$vendor")
    if [[ $mode == loopback ]]; then
      ns=$(host_ns lo)
      envs=("DATRI_DDS=$v" "DATRI_DDS_INTERFACE=127.0.0.1")
    else
      ns=$(host_ns "$h")
      mapfile -t envs < <(dds_env "$h" "$v" "$disc" "$role" "$dir")
    fi
    ip netns exec "$ns" env "${envs[@]}" DATRI_DDS_DOMAIN=77 "$@" > "$dir/$name.log" 2>&1 &
    pids+=($!); names+=("$name")
  }
  if [[ $mode == loopback ]]; then
    ip netns add "$(host_ns lo)" 2>/dev/null || true
    ip -n "$(host_ns lo)" link set lo up
  fi
  # Order: the estimator first (it is the discovery server with -D server), the episode master
  # (target) last.
  start te estimator server "$(bin datri-estimator)" "${common[@]}"
  if [[ -n $probe ]]; then
    start te probe client "$(bin datri_lan_probe)" --mode "$network" --time-scale "$ts" \
      --out "$dir/probe.json"
  fi
  [[ $network == emulated ]] && start ch channel client "$(bin datri-channel)" "${common[@]}"
  local i
  for ((i = 0; i < agents; ++i)); do
    start "a$i" "agent_$i" client "$(bin datri-agent)" --id "$i" "${common[@]}"
  done
  if [[ $mode == lan && $loss != 0 ]]; then
    command -v iptables >/dev/null || die "iptables not found"
    for ((i = 0; i < agents; ++i)); do
      ip netns exec "$(host_ns "a$i")" iptables -A OUTPUT -o eth0 -p udp \
        -m statistic --mode random --probability "$loss" -j DROP
    done
    log "kernel loss $loss on the egress of a0..a$((agents - 1))"
  fi
  start te target client "$(bin datri-target)" "${common[@]}"
  local target_pid=${pids[-1]} rc=0
  log "$mode run ($vendor, ${disc}, network $network) -> $dir"
  wait "$target_pid" || rc=$?
  [[ $rc == 0 ]] || log "target exited with $rc"
  # The others finish their last episode and write their reports; give them 60 s.
  local deadline=$((SECONDS + 60)) k
  for ((k = 0; k < ${#pids[@]}; ++k)); do
    [[ ${names[k]} == probe ]] && continue
    while kill -0 "${pids[k]}" 2>/dev/null && ((SECONDS < deadline)); do sleep 0.5; done
    if kill -0 "${pids[k]}" 2>/dev/null; then
      log "${names[k]} still running: SIGTERM"; kill -TERM "${pids[k]}" 2>/dev/null || true
    fi
    local prc=0; wait "${pids[k]}" || prc=$?
    [[ $prc == 0 ]] || { log "${names[k]} exited with $prc (log $dir/${names[k]}.log)"; rc=1; }
  done
  for ((k = 0; k < ${#pids[@]}; ++k)); do
    [[ ${names[k]} == probe ]] || continue
    kill -TERM "${pids[k]}" 2>/dev/null || true; wait "${pids[k]}" || true
  done
  if [[ $mode == lan && $loss != 0 ]]; then
    for ((i = 0; i < agents; ++i)); do
      ip netns exec "$(host_ns "a$i")" iptables -D OUTPUT -o eth0 -p udp \
        -m statistic --mode random --probability "$loss" -j DROP || true
    done
  fi
  [[ $mode == loopback ]] && ip netns del "$(host_ns lo)" 2>/dev/null
  [[ -s $dir/metrics.json ]] || { log "no metrics.json in $dir"; return 1; }
  return "$rc"
}

# ---------------------------------------------------------------------------------------------
lan_up_for() {  # bring a LAN up for this command and take it down on exit
  cmd_up -n "$agents" "$@"
  trap 'cmd_down' EXIT
}

cmd_run() { parse_run_opts "$@"; need_root; run_system lan "$out/lan"; }
cmd_loopback() { parse_run_opts "$@"; need_root; run_system loopback "$out/loopback"; }

cmd_check() {
  parse_run_opts "$@"; need_root
  local up_opts=()
  [[ $disc == unicast || $disc == server ]] && up_opts=(--no-multicast)
  lan_up_for "${up_opts[@]}"
  if [[ ${#up_opts[@]} -gt 0 ]]; then  # prove that no multicast is needed: drop it everywhere
    local h
    for h in $(lan_hosts); do
      ip netns exec "$(host_ns "$h")" iptables -A OUTPUT -d 224.0.0.0/4 -j DROP
    done
  fi
  run_system loopback "$out/loopback"
  run_system loopback "$out/loopback2"
  run_system lan "$out/lan"
  python3 "$here/compare_metrics.py" --tol "$tol" "$out/loopback/metrics.json" \
    "$out/loopback2/metrics.json" "$out/lan/metrics.json" | tee "$out/check.txt"
  return "${PIPESTATUS[0]}"
}

cmd_compare() {
  parse_run_opts "$@"; need_root
  [[ $loss == 0 ]] && loss=0.1
  lan_up_for
  local ts
  # Emulated: the same loss in datri-channel, every step transmitted, no added latency (the
  # direct LAN adds none either).
  local ch=env.channel.inter_agent
  local em_sets=(--set system.network=emulated
                 --set "$ch.interval.model=fixed" --set "$ch.interval.value_s=0"
                 --set "$ch.latency.model=fixed" --set "$ch.latency.value_s=0"
                 --set "$ch.loss.model=bernoulli" --set "$ch.loss.drop_prob=$loss")
  local saved_sets=("${sets[@]}") saved_loss=$loss
  sets=("${saved_sets[@]}" --set system.network=direct)
  run_system lan "$out/direct" probe
  sets=("${saved_sets[@]}" "${em_sets[@]}"); loss=0
  run_system lan "$out/emulated" probe
  loss=$saved_loss; sets=("${saved_sets[@]}")
  python3 "$here/report.py" --loss "$loss" --vendor "$vendor" --discovery "$disc" \
    --config "$scenario" "$out/direct" "$out/emulated" > "$out/report.md"
  cat "$out/report.md"
}

[[ $# -ge 1 ]] || usage 2
cmd=$1; shift
case $cmd in
  up) cmd_up "$@" ;; down) cmd_down ;; status) cmd_status ;; exec) cmd_exec "$@" ;;
  peer-test) cmd_peer_test "$@" ;;
  run) cmd_run "$@" ;; loopback) cmd_loopback "$@" ;;
  check) cmd_check "$@" ;; compare) cmd_compare "$@" ;;
  -h|--help|help) usage 0 ;;
  *) die "unknown command '$cmd' (try --help)" ;;
esac
