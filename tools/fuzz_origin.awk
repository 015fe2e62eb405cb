# Where a sanitizer or libFuzzer report from tools/fuzz.sh starts (docs/reliability.md#fuzzing):
# prints "millsim" when the first frame of the first stack that is neither the sanitizer or
# fuzzer runtime nor the C/C++ runtime lies in millsim's sources (or no frame tells), else the
# third-party library it lies in (e.g. libhdf5_serial.so.103). Set repo= to the source folder.
/^    #[0-9]+ 0x/ {
  in_stack = 1
  if (done) next
  line = $0
  if (match(line, /\(\/[^)]*\+0x[0-9a-f]+\)/)) {              # (module+offset): no source line
    module = substr(line, RSTART + 1, RLENGTH - 2)
    sub(/\+0x[0-9a-f]+$/, "", module)
    n = split(module, parts, "/"); base = parts[n]
    if (base ~ /^(libc\.so|libstdc\+\+|libgcc_s|libm\.so|ld-linux)/) next
    if (module ~ /^\/(usr\/)?lib\// && base !~ /^(libmillsim|millsim_plugin)/) { origin = base; done = 1 }
    next
  }
  if (index(line, " " repo "/") > 0) { origin = "millsim"; done = 1 }
  next
}
in_stack && /^$/ { if (!done) { origin = "millsim"; done = 1 } }
END { print (origin == "" ? "millsim" : origin) }
