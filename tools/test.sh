#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite (the README's test command).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
cd build
# ctest runs tests side by side and many use every core: threads that sleep at OpenMP barriers
# instead of spinning keep that oversubscription cheap (docs/performance.md: 3.1x on a shared
# machine). Results do not depend on it.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ctest --output-on-failure -j"$(nproc)" "$@"
