#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: install what is missing, build, then run a job.
#   scripts/setup.sh run [restock run options]         -> the main job: the task on the default scenario
#   scripts/setup.sh render [restock render options]   -> what the sensors see on the default scenario
#   scripts/setup.sh test                              -> the whole test suite (ctest)
#   scripts/setup.sh build                             -> set-up and build only
#   scripts/setup.sh fuzz [RUNS] [TARGET...]           -> the libFuzzer targets (scripts/fuzz.sh)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RESTOCK_BUILD_DIR:-$repo/build}"
job="${1:-run}"
shift || true

# Debian packages the project builds and runs against (nothing else is ever downloaded).
packages=(
  cmake g++ make pkg-config ccache
  libmujoco-dev libosmesa6-dev
  libeigen3-dev libpcl-dev mpi-default-dev libompl-dev libfcl-dev liboctomap-dev
  libnlopt-cxx-dev liborocos-kdl-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libstb-dev libgtest-dev
  libavcodec-dev libavformat-dev libswscale-dev
  libsqlite3-dev libboost-dev
)
# What only the tests need: a real browser for the HTML report, a real Slurm for the batch shards.
test_packages=(chromium slurm-wlm munge)
[ "$job" = test ] && packages+=("${test_packages[@]}")
# What only the fuzz targets need: clang and its libFuzzer and sanitizer runtimes.
fuzz_packages=(clang libclang-rt-dev)
[ "$job" = fuzz ] && packages+=("${fuzz_packages[@]}")

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "$(nproc)"
}

install_missing
[ "$job" = fuzz ] && exec "$repo/scripts/fuzz.sh" "$@"  # its own small clang build (tests/fuzz/)
configure_and_build

case "$job" in
  build) ;;
  run)
    out="$repo/out/run"
    "$build/restock" run --out "$out" "$@"
    echo "setup: result.json and pictures written to $out"
    ;;
  render)
    out="$repo/out/default"
    "$build/restock" render --out "$out" "$@"
    echo "setup: pictures and results written to $out"
    ;;
  test)
    cd "$build"
    ctest --output-on-failure -j "$(nproc)" "$@"
    ;;
  *) echo "setup: unknown job '$job' (run | render | test | build)" >&2; exit 2 ;;
esac
