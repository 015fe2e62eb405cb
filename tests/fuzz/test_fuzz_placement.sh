#!/usr/bin/env bash
# How tools/fuzz.sh places a finding that does not crash again on replay (docs/reliability.md#fuzzing):
# by the report its fuzzing process wrote, found through the folder that holds its bytes. A stub
# stands in for a libFuzzer target: in fork mode it "crashes" once, leaving the artifact, its
# input folder (millsim-fuzz-PID-*) and, unless told not to, a sanitizer report at log_path.PID;
# replayed, it runs clean. Run by ctest (label unit); exits non-zero on the first wrong answer.
set -uo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/fuzz-placement-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build/fuzz"
stub=$work/build/fuzz/fuzz_stub
cat > "$stub" <<'STUB'
#!/usr/bin/env bash
case " $* " in *" -fork=1 "*) ;; *) exit 0 ;; esac   # a replay: the fault does not show
for arg; do case $arg in -artifact_prefix=*) prefix=${arg#-artifact_prefix=} ;; esac; done
folder=$(mktemp -d "$TMPDIR/millsim-fuzz-$$-XXXXXX")
printf 'damaged bytes' > "$folder/input.h5"
printf 'damaged bytes' > "${prefix}crash-0123456789abcdef"
log_path=$(tr ':' '\n' <<< "$ASAN_OPTIONS" | sed -n 's/^log_path=//p')
case $STUB_REPORT in
  hdf5) printf '%s\n' "==$$==ERROR: AddressSanitizer: heap-use-after-free on address 0x617000005a80" \
          "    #0 0x55c048c3e1c3 in memcpy (/build/fuzz/fuzz_stub+0x821c3)" \
          "    #1 0x7f8e32590f18  (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x190f18)" \
          "    #2 0x7f8e325b4ca4 in H5O__msg_iterate_real (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x1b4ca4)" \
          "    #3 0x7f8e3245c62a in H5Aexists_by_name (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x5c62a)" \
          "    #4 0x7f8e34f79e1b in millsim::open_attribute() $PWD/framework/io/src/hdf5.cpp:231:7" "" > "$log_path.$$" ;;
  millsim) printf '%s\n' "==$$==ERROR: AddressSanitizer: heap-buffer-overflow on address 0x617000005a80" \
             "    #0 0x7f8e34f79e1b in millsim::read_state() $PWD/framework/app/src/state_file.cpp:201:33" \
             "    #1 0x7f8e3245c62a in H5Aexists_by_name (/lib/x86_64-linux-gnu/libhdf5_serial.so.103+0x5c62a)" "" > "$log_path.$$" ;;
esac
echo "#100: cov: 10 ft: 10 corp: 1 exec/s 100 oom/timeout/crash: 0/0/1 time: 1s job: 1 dft_time: 0"
echo "INFO: exiting: 0 time: 1s"
STUB
chmod +x "$stub"

failures=0
expect() {  # REPORT EXIT_CODE TEXT: tools/fuzz.sh's exit code and a line of its output
  local report=$1 code=$2 text=$3 output status
  output=$(STUB_REPORT=$report MILLSIM_CHECK_BUILD=$work/build "$repo/tools/fuzz.sh" fuzz_stub 1 2>&1)
  status=$?
  if [ $status -ne "$code" ] || ! grep -qF -- "$text" <<< "$output"; then
    echo "FAILED with a report $report: expected exit $code and '$text', got exit $status:"
    echo "$output"
    failures=$((failures + 1))
  fi
}
expect hdf5 0 "1 inside third-party code (libhdf5_serial.so.103 x1; tests/fuzz/third-party.txt; 1 of them placed by their fuzzing process's report)"
expect millsim 1 "millsim (by its fuzzing process's report; not reproduced on replay)"
expect none 1 "millsim (not reproduced on replay, no report of its fuzzing process)"
[ $failures -eq 0 ] && echo "fuzz.sh placed all three findings as expected"
exit $failures
