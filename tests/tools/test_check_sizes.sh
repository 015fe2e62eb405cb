#!/usr/bin/env bash
# tools/check-sizes.py on a made-up tree whose long file and functions are known: it must list
# exactly those (a function of 81 lines, a constructor with an initialiser list of brace
# initialisers, a member defined in its class, a lambda counted with its function, a call
# operator, a function-try-block), pass a
# function of exactly 80 lines, skip braces in comments and strings, honour an exception, and
# exit 0 on the project's own framework/.
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
check="$source_dir/tools/check-sizes.py"
root="$(mktemp -d)"
trap 'rm -rf "$root"' EXIT
mkdir -p "$root/framework/app" "$root/tools"

body() {  # $1 lines of body between the braces
  for ((k = 0; k < $1; ++k)); do echo "  x += $k;  // a { in a comment"; done
}
{
  echo "namespace demo {"
  echo "int long_one(int x) {"; body 79; echo "}"            # 81 lines: over
  echo "int exact_one(int x) {"; body 78; echo "}"           # 80 lines: the limit
  echo "struct S {"
  echo "  int a_, b_;"
  echo "  S(int a) : a_{a}, b_(a) {"; body 80; echo "  }"    # 82 lines: over
  echo "  int member() const {"; body 3; echo "  }"
  echo "};"
  echo "int with_lambda(int x) {"
  echo "  auto f = [&](int y) {"; body 60; echo "  };"
  body 19; echo "  const char* s = \"} {\"; return f(x) + (s != nullptr);"; echo "}"   # 1+1+60+1+19+1+1 = 84: over
  echo "}  // namespace demo"
} > "$root/framework/app/functions.cpp"
{
  echo "struct Call {"
  echo "  int operator()(int x) const {"; body 79; echo "  }"   # 81 lines: over
  echo "};"
  echo "int guarded(int x) try {"; body 79; echo "} catch (...) {"; echo "  return 0;"; echo "}"   # 81 lines: over
} > "$root/framework/app/more.cpp"
for ((k = 0; k < 501; ++k)); do echo "// line $k"; done > "$root/framework/app/long_file.hpp"

output="$(python3 "$check" "$root" || true)"
echo "$output"
expect() { grep -qF "$1" <<<"$output" || { echo "FAIL: missing: $1"; exit 1; }; }
expect "framework/app/long_file.hpp: 501 lines"
expect "framework/app/functions.cpp:2: a function of 81 lines"
constructor=$((2 + 81 + 80 + 2))
expect "framework/app/functions.cpp:$constructor: a function of 82 lines"
with_lambda=$((constructor + 82 + 5 + 1))
expect "framework/app/functions.cpp:$with_lambda: a function of 84 lines"
expect "framework/app/more.cpp:2: a function of 81 lines"
expect "framework/app/more.cpp:84: a function of 81 lines"
[ "$(grep -c "over the limits\|lines (the limit" <<<"$output")" -eq 7 ] || { echo "FAIL: more or fewer findings than expected"; exit 1; }

# an exception listed with its reason passes
echo "framework/app/long_file.hpp  # a generated table" > "$root/tools/size-exceptions.txt"
output="$(python3 "$check" "$root" || true)"
if grep -qF "long_file.hpp" <<<"$output"; then echo "FAIL: the listed exception is still reported"; exit 1; fi

python3 "$check" "$source_dir"
echo "test_check_sizes: ok"
