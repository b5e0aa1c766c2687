#!/usr/bin/env bash
# Installs every Debian 12 package crawlbench needs to build, test and report.
# This is the one place that lists them. Safe to run again: apt-get skips what is present.
#   scripts/install-deps.sh [--fuzz]
# --fuzz adds clang-14 and its libFuzzer runtime for scripts/fuzz.sh (CI does not need them).
set -euo pipefail

fuzz=0
for arg in "$@"; do
  case $arg in
    --fuzz) fuzz=1 ;;
    *) echo "install-deps: unknown option '$arg' (known: --fuzz)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  build-essential cmake pkg-config git clang-format
  # physics, geometry, models
  libbullet-dev libbullet-extras-dev libeigen3-dev liburdfdom-dev liburdfdom-headers-dev
  libassimp-dev libembree-dev
  # configuration, CLI, outputs
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libsqlite3-dev libpng-dev
  # parallelism
  libtbb-dev libopenmpi-dev openmpi-bin
  # statistics: quantiles and special functions
  libboost-math-dev
  # a local single-node Slurm for the tests of scripts/slurm (scripts/slurm/local-cluster.sh)
  slurm-wlm munge
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the gate's tests: junit.xml against the JUnit schema (xmllint) and read by a JUnit
  # consumer (junitparser); the SQLite history queried with the sqlite3 shell
  libxml2-utils python3-junitparser sqlite3
  # reports
  python3 python3-matplotlib python3-numpy
  # replays (video encoding) and the report test (headless browser)
  ffmpeg chromium
)
if [[ $fuzz -eq 1 ]]; then
  # scripts/fuzz.sh: clang with libFuzzer, ASan and UBSan runtimes
  packages+=(clang-14 libclang-rt-14-dev)
fi

if [[ $(id -u) -ne 0 ]]; then
  sudo=sudo
else
  sudo=
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
