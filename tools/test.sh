#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite (the README's test command): the
# Release build's tests, then the checking build's (tools/check-build.sh: the unit and physics
# tests under AddressSanitizer and UndefinedBehaviorSanitizer, and every fuzz target for 60 s).
# --no-checks leaves the checking build out; other arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
checks=1
if [ "${1:-}" = "--no-checks" ]; then checks=0; shift; fi
tools/install-deps.sh
tools/build.sh
# The Slurm test (label slurm) needs a Slurm: a one-node one on this machine, started as root.
# Where that is possible, a Slurm that does not come up fails the suite (MILLSIM_REQUIRE_SLURM).
if [ "$(id -u)" -eq 0 ] || sudo -n true 2>/dev/null; then
  tools/slurm/local-slurm.sh start
  export MILLSIM_REQUIRE_SLURM=1
else
  echo "test: not root and no sudo: no local Slurm, the Slurm test is skipped"
fi
cd build
# ctest runs tests side by side and many use every core: threads that sleep at OpenMP barriers
# instead of spinning keep that oversubscription cheap (docs/performance.md: 3.1x on a shared
# machine). Results do not depend on it.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
ctest --output-on-failure -j"$(nproc)" "$@"
cd ..
if [ $checks -eq 1 ]; then tools/check-build.sh; fi
