#!/usr/bin/env bash
# Installs the Debian 12 packages that rheosweep's build, tests and reports
# need. Idempotent, and quiet when everything is already there.
#   deploy/install-deps.sh            build + tests
#   deploy/install-deps.sh --slurm    also slurm-wlm and munge (Slurm tests)
#   deploy/install-deps.sh --bench    also lammps (engine speed side by side, docs/performance.md)
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libsqlite3-dev sqlite3 nlohmann-json3-dev libspdlog-dev
  libzmq3-dev cppzmq-dev libsodium-dev libcli11-dev catch2
  python3 python3-jsonschema   # schema agreement tests (independent validator)
  python3-zmq                  # protocol conformance test: a worker that is not the C++ one
  gnuplot-nox                  # `rheosweep report` figures (PNG + SVG)
  chromium chromium-driver     # report test: index.html opened in headless Chromium, every image loaded
  libcairo2-dev                # snapshot pictures (PNG + SVG)
  iproute2 procps              # process and network-namespace tests
  tcpdump                      # netns CURVE test: capture on the veth, no plaintext
)
if [[ "${1:-}" == "--slurm" ]]; then
  packages+=(slurm-wlm munge)
fi
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(lammps)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
