#include <catch2/catch.hpp>

#include "tools/run/estimator_comparison.h"
#include "tools/run/variant_run.h"

using namespace skidvio;

TEST_CASE("ba-<variant> is the filter variant with the BA", "[compare][ba]") {
  const Variant v = builtinVariant("ba-ordinary-b");
  CHECK(v.name == "ba-ordinary-b");
  const std::vector<std::string> expected = {"filter.mode=ordinary-b", "estimator=ba"};
  CHECK(v.overrides == expected);
  CHECK_THROWS_AS(builtinVariant("ba-nonsense"), InputError);
  CHECK_THROWS_AS(builtinVariant("ba-"), InputError);
}

TEST_CASE("filter and BA pairs and the verdict of issue 19's target", "[compare][ba]") {
  const auto pairs = estimatorPairs({"xi", "ordinary", "ba-xi", "ba-no-manifold"});
  REQUIRE(pairs.size() == 1);
  CHECK(pairs[0].first == "xi");
  CHECK(pairs[0].second == "ba-xi");

  const EstimatorNumbers ba{1.0, 0.5, 0.02, 0.9, 20.0, 50.0};
  auto verdict = [&](const EstimatorNumbers& filter) {
    const std::string row = estimatorComparisonRow("x", filter, ba);
    return row.substr(row.rfind("| ", row.size() - 3) + 2, row.size() - row.rfind("| ", row.size() - 3) - 5);
  };
  CHECK(verdict({1.2, 0.6, 0.02, 0.9, 4.0, 9.0}) == "holds");           // 1.2x at exactly 5x
  CHECK(verdict({1.21, 0.5, 0.02, 0.9, 2.0, 9.0}) == "no (accuracy)");  // ATE 1.21x
  CHECK(verdict({1.0, 0.61, 0.02, 0.9, 2.0, 9.0}) == "no (accuracy)");  // drift 1.22x
  CHECK(verdict({1.0, 0.5, 0.02, 0.9, 4.1, 9.0}) == "no (time)");       // 4.9x
  CHECK(verdict({2.0, 0.5, 0.02, 0.9, 10.0, 9.0}) == "no (accuracy, time)");
}
