#!/usr/bin/env bash
# How tools/fuzz.sh places findings (docs/reliability.md#fuzzing), with a stub standing in for a
# libFuzzer target: in fork mode it "crashes" once, leaving the artifact and, as the case asks,
# the folders of fuzzing processes (millsim-fuzz-PID-*, files nested as fuzz_study's are) and
# their sanitizer reports at log_path.PID; replayed, it runs clean unless the case makes it crash.
# A finding that runs clean on replay is set apart only when every process that crashed on its
# bytes left a report of its own at a listed third-party fault. Run by ctest (label unit).
set -uo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/fuzz-placement-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build/fuzz"
stub=$work/build/fuzz/fuzz_stub
cat > "$stub" <<'STUB'
#!/usr/bin/env bash
hdf5_report() {
  printf '%s\n' "==$1==ERROR: AddressSanitizer: heap-use-after-free on address 0x617000005a80" \
    "    #0 0x55c048c3e1c3 in memcpy (/build/fuzz/fuzz_stub+0x821c3)" \
    "    #1 0x7f8e32590f18  (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x190f18)" \
    "    #2 0x7f8e325b4ca4 in H5O__msg_iterate_real (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x1b4ca4)" \
    "    #3 0x7f8e3245c62a in H5Aexists_by_name (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x5c62a)" \
    "    #4 0x7f8e34f79e1b in millsim::open_attribute() $PWD/framework/io/src/hdf5.cpp:231:7" ""
}
millsim_report() {
  printf '%s\n' "==$1==ERROR: AddressSanitizer: heap-buffer-overflow on address 0x617000005a80" \
    "    #0 0x7f8e34f79e1b in millsim::read_state() $PWD/framework/app/src/files/state_file.cpp:201:33" \
    "    #1 0x7f8e3245c62a in H5Aexists_by_name (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x5c62a)" ""
}
folder() {  # PID BYTES: a fuzzing process's folder holding BYTES, nested as fuzz_study writes it
  local dir
  dir=$(mktemp -d "$TMPDIR/millsim-fuzz-$1-XXXXXX")
  mkdir -p "$dir/scenarios/fuzz" && printf '%s' "$2" > "$dir/scenarios/fuzz/input.yaml"
}
case " $* " in
  *" -fork=1 "*) ;;
  *) if [ "$STUB_CASE" = reproduces ]; then hdf5_report $$ >&2; exit 1; fi; exit 0 ;;  # a replay
esac
for arg; do case $arg in -artifact_prefix=*) prefix=${arg#-artifact_prefix=} ;; esac; done
log_path=$(tr ':' '\n' <<< "$ASAN_OPTIONS" | sed -n 's/^log_path=//p')
[ "$STUB_CASE" = leak ] || printf 'damaged bytes' > "${prefix}crash-0123456789abcdef"
case $STUB_CASE in
  hdf5|reproduces) folder $$ 'damaged bytes'; hdf5_report $$ > "$log_path.$$" ;;
  millsim) folder $$ 'damaged bytes'; millsim_report $$ > "$log_path.$$" ;;
  no-report) folder $$ 'damaged bytes' ;;
  other-bytes) folder $$ 'other bytes'; hdf5_report $$ > "$log_path.$$" ;;
  twins) folder $$ 'damaged bytes'; hdf5_report $$ > "$log_path.$$"
         folder 99999999 'damaged bytes'; millsim_report 99999999 > "$log_path.99999999" ;;
  reused-pid) folder $$ 'damaged bytes'; folder $$ 'other bytes'; hdf5_report $$ > "$log_path.$$" ;;
  leak) printf '%s\n' "==$$==ERROR: LeakSanitizer: detected memory leaks" "" > "$log_path.$$" ;;
esac
echo "#100: cov: 10 ft: 10 corp: 1 exec/s 100 oom/timeout/crash: 0/0/1 time: 1s job: 1 dft_time: 0"
echo "INFO: exiting: 0 time: 1s"
STUB
chmod +x "$stub"

failures=0
expect() {  # CASE EXIT_CODE TEXT: tools/fuzz.sh's exit code and a line of its output
  local case=$1 code=$2 text=$3 output status
  output=$(STUB_CASE=$case MILLSIM_CHECK_BUILD=$work/build "$repo/tools/fuzz.sh" fuzz_stub 1 2>&1)
  status=$?
  if [ $status -ne "$code" ] || ! grep -qF -- "$text" <<< "$output"; then
    echo "FAILED, case $case: expected exit $code and '$text', got exit $status:"
    echo "$output"
    failures=$((failures + 1))
  fi
}
set_apart="1 inside third-party code (libhdf5_serial.so.103 x1; tests/fuzz/third-party.txt"
expect hdf5 0 "$set_apart; 1 of them placed by their fuzzing process's report)"
expect reproduces 0 "$set_apart), none in millsim's code"
expect millsim 1 "millsim (by its fuzzing process's report; not reproduced on replay)"
expect no-report 1 "millsim (not reproduced on replay; process"
expect other-bytes 1 "millsim (not reproduced on replay, no fuzzing process's folder holds it)"
expect twins 1 "millsim (by its fuzzing process's report; not reproduced on replay)"
expect reused-pid 1 "left no report of its own"
expect leak 1 "a fuzzing process leaked memory"
[ $failures -eq 0 ] && echo "fuzz.sh placed the findings of all 8 cases as expected"
exit $failures
