#!/usr/bin/env bash
# Installs the Debian packages Tessera's build needs, when they are missing.
# As root it runs apt-get; otherwise it prints the line to run.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtinygltf-dev libtinyobjloader-dev libstb-dev
  libtbb-dev libhwy-dev libfmt-dev
  libmeshoptimizer-dev libopenscenegraph-dev libosmesa6-dev libfcl-dev libbullet-dev libopenmesh-dev libembree-dev   # peers: benchmarks, tests
  clang libclang-rt-14-dev        # fuzzers (TESSERA_FUZZ)
  clang-format
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
if [[ $(id -u) -eq 0 ]]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "deps.sh: missing packages; run as root:" >&2
  echo "  apt-get install ${missing[*]}" >&2
  exit 1
fi
