#include <catch2/catch.hpp>

#include "core/error.h"
#include "support/temp_dir.h"
#include "tools/eval/evaluation_inputs.h"

using namespace skidvio;
using Catch::Contains;
using skidvio::test::TempDir;

TEST_CASE("evaluation inputs come from a dataset folder, explicit files override, formats by extension", "[eval]") {
  TempDir dir;
  dir.write("ds/groundtruth/data.csv",
            "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z\n0,0,0,0,1,0,0,0\n100000000,1,0,0,1,0,0,0\n");
  dir.write("ds/gps0/data.csv", "#timestamp [ns],p_x [m],p_y [m],p_z [m]\n0,0,0,0\n");
  const auto est = dir.write("run/trajectory.tum", "0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n0.2 2 0 0 0 0 0 1\n");
  const auto gt_tum = dir.write("gt.tum", "# a comment\n0.05 5 0 0 0 0 0 1\n");

  EvaluationFiles files;
  files.estimate = est;
  files.dataset = dir.path() / "ds";
  EvaluationInputs in = loadEvaluationInputs(files);
  CHECK(in.estimate.size() == 3);
  CHECK(in.groundtruth.size() == 2);  // ASL csv
  CHECK(in.groundtruth[1].T.p.x() == 1.0);
  CHECK(in.gps.size() == 1);
  CHECK(in.xi_truth.empty());
  CHECK(in.groundtruth_name == (dir.path() / "ds" / "groundtruth" / "data.csv").string());

  files.groundtruth = gt_tum;  // TUM, overrides the dataset's
  in = loadEvaluationInputs(files);
  REQUIRE(in.groundtruth.size() == 1);
  CHECK(in.groundtruth[0].t_ns == 50000000);
  CHECK(in.groundtruth_name == gt_tum.string());

  files.dataset = dir.path() / "nope";
  CHECK_THROWS_WITH(loadEvaluationInputs(files), Contains("nope") && Contains("does not exist"));
  files.dataset.reset();
  files.pose_covariance = dir.write("bad_cov.csv", "#timestamp [ns],P00\n0,1\n");
  CHECK_THROWS_AS(loadEvaluationInputs(files), InputError);
}
