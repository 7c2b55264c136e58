#include <catch2/catch.hpp>

#include "tools/run/variant_run.h"

using namespace skidvio;

TEST_CASE("built-in variants map to config overrides, unknown names list the valid ones", "[compare]") {
  CHECK(builtinVariant("ordinary").overrides == std::vector<std::string>{"filter.mode=ordinary"});
  CHECK(builtinVariant("no-wheels").overrides == std::vector<std::string>{"filter.use_wheels=false"});
  CHECK_THROWS_WITH(builtinVariant("xy"), Catch::Contains("--variants") && Catch::Contains("ordinary-b"));
}

TEST_CASE("the drift table has a row per dataset and the drift of each variant", "[compare]") {
  auto result = [](const std::string& dataset, const std::string& variant, const Vec3& drift) {
    VariantResult r;
    r.dataset = dataset;
    r.variant = variant;
    RunAccuracy a;
    a.final_drift = drift;
    a.path_length_m = 632.6;
    r.accuracy = a;
    return r;
  };
  const std::vector<VariantResult> results = {result("loop", "xi", Vec3(0.793, 1.274, 1.213)),
                                              result("loop", "ordinary", Vec3(-27.506, -6.272, 6.315)),
                                              result("hills", "xi", Vec3(0.1, 0.2, 0.3))};
  const std::string md = driftTableMarkdown(results, {"xi", "ordinary"});
  CHECK_THAT(md, Catch::Contains("| loop | 632.6 | 1.930 | 0.793 | 1.274 | 1.213 | 28.910 | -27.506 | -6.272 | 6.315 |"));
  CHECK_THAT(md, Catch::Contains("| hills | 632.6 | 0.374 | 0.100 | 0.200 | 0.300 | - | - | - | - |"));
  CHECK_THAT(md, !Catch::Contains("RMSE against GPS"));  // no GPS in these results
  const std::string csv = resultsCsv(results);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);
  CHECK_THAT(csv, Catch::Contains("loop,ordinary,632.6,"));
}

TEST_CASE("a dataset's name is its folder's, with or without a trailing separator", "[compare]") {
  CHECK(datasetName("runs/data") == "data");
  CHECK(datasetName("runs/data/") == "data");
  CHECK(datasetName("data") == "data");
}
