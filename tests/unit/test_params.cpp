#include "../support.hpp"

#include <millsim/params.hpp>

#include <catch2/catch.hpp>

using namespace millsim;
using Catch::Matchers::Contains;

namespace {

struct Checked {
  Params params;
  Diagnostics diagnostics;
  std::string text() const {
    std::string all;
    for (const auto& d : diagnostics.items()) all += d.str() + "\n";
    return all;
  }
};

Checked check_block(const std::string& yaml, const ParamSpecs& specs) {
  static YamlContext context{"block.yaml", {}};
  Checked result;
  BlockValidator check(context, result.diagnostics);
  result.params = check.validate(YAML::Load(yaml), "law", specs);
  return result;
}

const ParamSpecs specs{ParamSpec::number("kn", "N/m", "stiffness").positive(),
                       ParamSpec::number("mu", "-", "friction").non_negative().with_default("0.5"),
                       ParamSpec::integer("count", "how many").with_default("3").at_least(1),
                       ParamSpec::boolean("flag", "a switch").with_default("false"),
                       ParamSpec::choice("mode", {"fast", "exact"}, "a mode").with_default("fast"),
                       ParamSpec::vec3("axis", "-", "an axis").with_default("[0, 1, 0]")};

}  // namespace

TEST_CASE("valid blocks get their defaults filled in", "[params]") {
  auto r = check_block("{kn: 1.0e5}", specs);
  REQUIRE(r.diagnostics.empty());
  CHECK(r.params.number("kn") == 1e5);
  CHECK(r.params.number("mu") == 0.5);
  CHECK(r.params.integer("count") == 3);
  CHECK_FALSE(r.params.boolean("flag"));
  CHECK(r.params.string("mode") == "fast");
  CHECK(r.params.vec3("axis") == Vec3(0, 1, 0));
}

TEST_CASE("unknown keys are reported with a suggestion and position", "[params]") {
  auto r = check_block("kn: 1.0e5\nmuu: 0.3\n", specs);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK_THAT(r.text(), Contains("block.yaml:2:1: law.muu: unknown key; did you mean 'mu'?"));
}

TEST_CASE("wrong types, missing keys, ranges and non-finite numbers are all reported at once", "[params]") {
  auto r = check_block("mu: -1\ncount: 2.5\nflag: maybe\nmode: exakt\naxis: [1, 2]\n", specs);
  const std::string text = r.text();
  CHECK(r.diagnostics.size() == 6);
  CHECK_THAT(text, Contains("law.kn: missing required key"));
  CHECK_THAT(text, Contains("block.yaml:1:5: law.mu: value -1 is out of range: expected >= 0"));
  CHECK_THAT(text, Contains("block.yaml:2:8: law.count: expected an integer"));
  CHECK_THAT(text, Contains("block.yaml:3:7: law.flag: expected true or false"));
  CHECK_THAT(text, Contains("law.mode: expected one of fast, exact, got 'exakt'; did you mean 'exact'?"));
  CHECK_THAT(text, Contains("block.yaml:5:7: law.axis: expected a vector of 3 numbers"));

  auto bad_numbers = check_block("kn: .inf\nmu: .nan\n", specs);
  CHECK(bad_numbers.diagnostics.size() == 2);
  CHECK_THAT(bad_numbers.text(), Contains("block.yaml:1:5: law.kn: expected a finite number, got '.inf'"));
  CHECK_THAT(bad_numbers.text(), Contains("law.mu: expected a finite number"));

  auto not_number = check_block("kn: stiff\n", specs);
  CHECK_THAT(not_number.text(), Contains("block.yaml:1:5: law.kn: expected a number, got 'stiff'"));
}

TEST_CASE("a failed value: its default stands in, or asking for it throws and the diagnostics are reported",
          "[params]") {
  auto r = check_block("mu: -1\ncount: 0\nflag: maybe\n", specs);  // kn missing: required, no default
  CHECK(r.diagnostics.size() == 4);
  CHECK(r.params.number("mu") == 0.5);  // the defaults, for the block's own cross-checks
  CHECK(r.params.integer("count") == 3);
  CHECK_FALSE(r.params.boolean("flag"));
  CHECK_FALSE(r.params.has("kn"));
  CHECK_THROWS_AS(r.params.number("kn"), InvalidParameterError);
  auto bad_kn = check_block("kn: -5\n", specs);
  CHECK_THROWS_AS(bad_kn.params.number("kn"), InvalidParameterError);
  // what a loader shows: the value's own error, not the builder's request
  const std::string shown = test_support::input_error_of(
      [&] { reporting_diagnostics(bad_kn.diagnostics, [&] { return bad_kn.params.number("kn"); }); });
  CHECK_THAT(shown, Contains("block.yaml:1:5: law.kn: value -5 is out of range: expected > 0 N/m"));
  CHECK_THAT(shown, !Contains("no valid value"));
  // an undeclared name is still the builder's own mistake
  CHECK_THROWS_WITH(r.params.number("kt"), Contains("parameter 'kt' was not declared"));
}

TEST_CASE("an integer's own range is reported before int's", "[params]") {
  auto r = check_block("kn: 1\ncount: -3.0e9\n", specs);
  CHECK_THAT(r.text(), Contains("law.count: value -3e+09 is out of range: expected >= 1"));
  auto big = check_block("kn: 1\ncount: 3.0e9\n", specs);
  CHECK_THAT(big.text(), Contains("law.count: expected an integer between -2147483648 and 2147483647, got '3.0e9'"));
}

TEST_CASE("a block that is not a map is reported", "[params]") {
  auto r = check_block("[1, 2]", specs);
  CHECK_THAT(r.text(), Contains("law: expected a map of keys"));
}

TEST_CASE("a key given twice is reported", "[params]") {
  auto r = check_block("kn: 1\nkn: 2\n", specs);
  CHECK_THAT(r.text(), Contains("block.yaml:2:1: law.kn: key given twice"));
}

TEST_CASE("closest_match suggests only likely typos", "[params]") {
  CHECK(closest_match("restitusion", {"restitution", "kn"}) == "restitution");
  CHECK(closest_match("xyz", {"restitution", "kn"}).empty());
}

TEST_CASE("range text describes every bound", "[params]") {
  CHECK(ParamSpec::number("a", "", "").positive().range_text() == "> 0");
  CHECK(ParamSpec::number("a", "", "").above(0).at_most(1).range_text() == "(0, 1]");
  CHECK(ParamSpec::number("a", "", "").range_text().empty());
}
