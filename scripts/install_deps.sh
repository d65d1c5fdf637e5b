#!/usr/bin/env bash
# Installs koopctl's build and test dependencies from Debian's archive. Idempotent: packages
# already present are not fetched again. Uses sudo only when not root.
set -euo pipefail
packages=(
  build-essential cmake
  libeigen3-dev libceres-dev libsuitesparse-dev libnlopt-cxx-dev nlohmann-json3-dev libcli11-dev
  libtbb-dev
  libmatio-dev zlib1g-dev pkg-config
  liborocos-kdl-dev liburdfdom-dev
  libalglib-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest python3-sklearn
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  gnuplot-nox
  clang libclang-rt-14-dev llvm
  python3 python3-pytest python3-numpy python3-pandas python3-jsonschema
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install_deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
