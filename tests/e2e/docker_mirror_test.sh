#!/usr/bin/env bash
# The Debian mirror deploy/docker/e2e.sh makes its base image from (e2e.sh --print-mirror, no
# root, no docker), on apt configurations written here: deb822 .sources files only (a Debian 12
# host without /etc/apt/sources.list, where the script used to end silently), a one-line
# sources.list only, both with the one-line file first, a security archive that is no mirror,
# and nothing at all (the default mirror).
#   docker_mirror_test.sh <e2e.sh>
set -uo pipefail
case "${1:-}" in -h | --help) sed -n '2,7p' "$0"; exit 0 ;; esac
[[ $# -ge 1 ]] || { sed -n '2,7p' "$0" >&2; exit 2; }
e2e=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# expect NAME WANT: prints e2e.sh --print-mirror on $tmp/NAME, which must exit 0 with WANT.
expect() {
  local got rc
  got=$(DATRI_APT_ETC=$tmp/$1 bash "$e2e" --print-mirror 2>&1)
  rc=$?
  if [[ $rc -ne 0 || $got != "$2" ]]; then
    echo "FAIL: $1: exit $rc, printed '$got', expected '$2'"
    fail=1
  else
    echo "ok: $1: $got"
  fi
}

mkdir -p "$tmp/deb822/sources.list.d"
cat >"$tmp/deb822/sources.list.d/debian.sources" <<'SRC'
Types: deb
URIs: http://mirror.example.org/debian
Suites: bookworm bookworm-updates
Components: main

Types: deb
URIs: http://mirror.example.org/debian-security
Suites: bookworm-security
Components: main
SRC
expect deb822 http://mirror.example.org/debian

mkdir -p "$tmp/oneline"
echo 'deb http://ftp.example.net/debian bookworm main contrib' >"$tmp/oneline/sources.list"
expect oneline http://ftp.example.net/debian

mkdir -p "$tmp/both/sources.list.d"
echo 'deb [arch=amd64] https://first.example.com/debian/ bookworm main' >"$tmp/both/sources.list"
cp "$tmp/deb822/sources.list.d/debian.sources" "$tmp/both/sources.list.d/"
expect both https://first.example.com/debian/

mkdir -p "$tmp/security_only/sources.list.d"
printf 'Types: deb\nURIs: http://security.example.org/debian-security\nSuites: bookworm-security\n' \
  >"$tmp/security_only/sources.list.d/security.sources"
expect security_only http://deb.debian.org/debian

mkdir -p "$tmp/empty"
expect empty http://deb.debian.org/debian
expect missing http://deb.debian.org/debian  # no such folder

[[ $fail -eq 0 ]] && echo "PASS: e2e.sh --print-mirror"
exit $fail
