#!/usr/bin/env bash
# Installs what surge needs on Debian 12 (as root, or with sudo): compilers, CMake, the C++ libraries
# and the Python packages for plots. Only Debian packages; nothing else is downloaded.
set -euo pipefail
packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libyaml-dev libhdf5-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-scipy python3-matplotlib python3-h5py python3-yaml hdf5-tools
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "all dependencies present"
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
