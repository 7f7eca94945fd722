#!/usr/bin/env bash
# Fills a datri DDS profile template (deploy/dds/*.xml) for one host.
#   render.sh TEMPLATE -a ADDRESS [-p PEER1,PEER2,...] [-s SERVER] [-o OUT]
#   @ADDRESS@ <- ADDRESS, @SERVER@ <- SERVER, and every line holding @PEER@ is emitted once per
#   peer (with @PEER@ replaced). Without -o the result goes to stdout. Fails if a template variable
#   the template uses was not given.
set -euo pipefail
case "${1:-}" in -h | --help) sed -n '2,6{s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
usage() { sed -n '2,6{s/^# \{0,1\}//;p}' "$0" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
template=$1; shift
address="" peers="" server="" out=""
while getopts "a:p:s:o:h" opt; do
  case $opt in
    a) address=$OPTARG ;; p) peers=$OPTARG ;; s) server=$OPTARG ;; o) out=$OPTARG ;; *) usage ;;
  esac
done
[[ -r $template ]] || { echo "render.sh: cannot read '$template'" >&2; exit 2; }
need() { grep -q "@$1@" "$template" && [[ -z $2 ]] && { echo "render.sh: $template needs -$3" >&2; exit 2; }; return 0; }
need ADDRESS "$address" a; need PEER "$peers" p; need SERVER "$server" s
result=$(awk -v address="$address" -v peers="$peers" -v server="$server" '
  BEGIN { n = split(peers, plist, ",") }
  {
    line = $0
    gsub(/@ADDRESS@/, address, line); gsub(/@SERVER@/, server, line)
    if (line ~ /@PEER@/) {
      for (i = 1; i <= n; ++i) { l = line; gsub(/@PEER@/, plist[i], l); print l }
    } else print line
  }' "$template")
if [[ -n $out ]]; then printf '%s\n' "$result" > "$out"; else printf '%s\n' "$result"; fi
