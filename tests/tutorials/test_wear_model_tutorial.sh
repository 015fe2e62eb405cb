#!/usr/bin/env bash
# Runs docs/writing-wear-models.md top to bottom, as a user would: every ```sh block in order,
# from the source root, with $HOME/millsim and /tmp/ moved into a scratch folder and step 1's
# build left out (the suite's build is the one installed). Then checks what the page says the
# commands show: a Release build chosen without a build type, no unoptimised-plugin warning, the
# new model mapped on the shortened slice with its note that there is no convergence yet, and
# the plugin's own test passing.
#   tests/tutorials/test_wear_model_tutorial.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$1 build_dir=$2
scratch="$build_dir/tests/scratch/tutorial_wear_model"
rm -rf "$scratch" && mkdir -p "$scratch/tmp"
cd "$source_dir"
page=docs/writing-wear-models.md
script="$scratch/commands.sh"
awk '/^```sh$/ {on = 1; next} /^```$/ {on = 0} on' "$page" |
  sed -e '/^tools\/build.sh$/d' -e "s#cmake --install build #cmake --install '$build_dir' #" \
      -e "s#\$HOME/millsim#'$scratch/prefix'#g" -e "s#/tmp/#$scratch/tmp/#g" > "$script"
[ "$(grep -c . "$script")" -ge 9 ] || { echo "tutorial: expected the page's commands, got:"; cat "$script"; exit 1; }
echo "tutorial: running $(grep -c . "$script") commands of $page"
log="$scratch/output.log"
bash -ex "$script" > "$log" 2>&1 || { cat "$log"; echo "tutorial: a command of $page failed"; exit 1; }
fail() { cat "$log"; echo "tutorial: $1"; exit 1; }
grep -q "CMAKE_BUILD_TYPE:STRING=Release" "$scratch/tmp/impact_power/CMakeCache.txt" || fail "no Release build"
if grep -q "'impact_power'.*without optimisation" "$log"; then fail "the tutorial's plugin was reported unoptimised"; fi
grep -q "impact_power on liner: mean .* W/m^2" "$log" || fail "millsim wear did not map impact_power on the slice"
grep -q "impact_power on liner: no convergence c_k: it recorded 0.2 s, 0 full rotation(s)" "$log" ||
  fail "millsim wear did not say the run was shorter than a rotation"
grep -q "plugin_path:" "$scratch/tmp/slice/run.yaml" || fail "run.yaml has no plugin_path"
grep -q "100% tests passed" "$log" || fail "the plugin's own test did not run or pass"
echo "tutorial: $page ran top to bottom"
