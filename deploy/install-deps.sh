#!/usr/bin/env bash
# Installs every Debian 12 package datri needs to build, test and run. Idempotent; fails loudly.
#   deploy/install-deps.sh [--no-torch] [--no-tests]
#   --no-torch  leave out libtorch and OpenBLAS (for -DDATRI_WITH_TORCH=OFF builds: no trainer);
#               DATRI_WITH_TORCH=OFF in the environment does the same
#   --no-tests  leave out GoogleTest, Google Benchmark, OpenCV and gnuplot (the tests and
#               benchmarks need them; without gnuplot runs have no figures), for builds with
#               -DDATRI_BUILD_TESTS=OFF -DDATRI_BUILD_BENCHMARKS=OFF; DATRI_BUILD_TESTS=OFF does too
#   Installed size and time of each mode on a fresh Debian 12: deploy/README.md, "Install and build".
set -euo pipefail

torch=${DATRI_WITH_TORCH:-ON}
tests=${DATRI_BUILD_TESTS:-ON}
for arg in "$@"; do
  case $arg in
    --no-torch) torch=OFF ;;
    --no-tests) tests=OFF ;;
    -h|--help) sed -n '2,9{s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "install-deps: unknown argument '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

if [[ $(id -u) -ne 0 ]]; then
  SUDO=sudo
else
  SUDO=
fi

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # core libraries
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev
  # middleware: Fast DDS 2.9 (+ generator, needs a JRE) and Cyclone DDS 0.10 (+ idlc, ddsperf)
  libfastrtps-dev libfastcdr-dev fastddsgen cyclonedds-dev cyclonedds-tools
  # scripts: the LAN and e2e tests use these (namespaces, kernel loss, report formatting)
  iproute2 iptables procps python3
  # DDS Security: deploy/security/make-certs.sh makes the test CA and signs with it
  openssl
)

# tests and benchmarks; OpenCV (core, calib3d) is their reference for the camera model and the
# triangulation. The split packages, not libopencv-dev, which brings contrib, dnn, VTK and Qt.
# gnuplot-nox: datri-plot draws the figures with it (optional at run time; the plot tests need it).
[[ $tests == OFF ]] || PACKAGES+=(libgtest-dev libgmock-dev googletest libbenchmark-dev
                                  libopencv-core-dev libopencv-calib3d-dev gnuplot-nox)
# learning: libtorch; OpenBLAS so torch does not fall back to reference BLAS (20x slower)
[[ $torch == OFF ]] || PACKAGES+=(libtorch-dev libopenblas0-pthread)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if (( ${#missing[@]} == 0 )); then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
echo "install-deps: done"
