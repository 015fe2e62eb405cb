#!/usr/bin/env bash
# Installs millsim's build and test dependencies from Debian packages, and what its reports'
# plots need (python3 with matplotlib, numpy and yaml: `millsim run` of a study or sweep and
# `millsim wear` draw their plots through it; python3 also runs the size rule's check,
# tools/check-sizes.py, a test). Idempotent: packages already present are left as they are, and
# nothing is fetched when all are there.
# --docs: what building the docs alone needs beyond that (nothing more at present; kept so that
# older instructions work); --checks what the checking build needs (tools/check-build.sh: clang,
# its sanitizer and libFuzzer runtimes, LLVM's OpenMP); --compare what tools/compare-outputs.sh
# needs (h5diff).
set -euo pipefail

packages=(
  g++ cmake make pkg-config
  libyaml-cpp-dev libeigen3-dev libboost-dev libcli11-dev
  libhdf5-dev libvtk9-dev libgmsh-dev catch2
  python3 python3-matplotlib python3-numpy python3-yaml
)
case "${1:-}" in
  --docs) ;;
  --checks) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev) ;;
  --compare) packages+=(hdf5-tools) ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
