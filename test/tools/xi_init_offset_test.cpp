#include <catch2/catch.hpp>

#include <string>

#include "core/error.h"
#include "core/icr_model.h"
#include "tools/run/xi_init_offset.h"

using namespace skidvio;

TEST_CASE("xi init offset: five comma-separated numbers in xi order", "[cli]") {
  const Vec5 v = parseXiInitOffset("0.08,0.14,-0.10,0.2,0.2");
  CHECK(v(XiIndex::X_v) == 0.08);
  CHECK(v(XiIndex::Y_l) == 0.14);
  CHECK(v(XiIndex::Y_r) == -0.10);
  CHECK(v(XiIndex::alpha_l) == 0.2);
  CHECK(v(XiIndex::alpha_r) == 0.2);
  CHECK(parseXiInitOffset("0,0,0,0,1e-1")(XiIndex::alpha_r) == 0.1);
}

TEST_CASE("xi init offset: moves the filter's xi prior and the robot section config_used.yaml is written from",
          "[cli]") {
  RunConfig config;
  const Xi prior = (Xi() << 0.0, 0.3, -0.3, 1.0, 1.0).finished();
  config.filter.kinematics.xi_prior = config.base.robot.kinematics.xi_prior = prior;
  const Vec5 offset = (Vec5() << 0.08, 0.14, -0.10, 0.2, 0.2).finished();
  applyXiInitOffset(offset, config);
  CHECK((config.filter.kinematics.xi_prior - (prior + offset)).norm() < 1e-15);
  CHECK((config.base.robot.kinematics.xi_prior - (prior + offset)).norm() < 1e-15);
}

TEST_CASE("xi init offset: a bad value names the option and repeats what was given", "[cli]") {
  for (const std::string bad : {"0.08,0.14,-0.10,0.2", "0.08,0.14,-0.10,0.2,0.2,0.3", "0.08,0.14,-0.10,0.2,0.2,",
                                "0.08,0.14,x,0.2,0.2", "0.08,0.14,-0.10,0.2,0.2m", "0.08,,-0.10,0.2,0.2",
                                "0.08,0.14,-0.10,0.2,nan", ""}) {
    INFO("'" << bad << "'");
    try {
      parseXiInitOffset(bad);
      FAIL("expected an InputError");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()) == "--xi-init-offset: expected 5 comma-separated numbers, got '" + bad + "'");
    }
  }
}

TEST_CASE("xi init offset: an offset that makes the prior unusable names the option, a zero one passes", "[cli]") {
  RunConfig config;
  const Xi prior = (Xi() << 0.0, 0.3, -0.3, 1.0, 1.0).finished();
  config.filter.kinematics.xi_prior = config.base.robot.kinematics.xi_prior = prior;
  try {
    applyXiInitOffset((Vec5() << 0.0, -0.5, 0.5, 0.0, 0.0).finished(), config);  // Y_l < Y_r
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).rfind("--xi-init-offset: the xi prior plus the offset is unusable: ", 0) == 0);
  }
  CHECK((config.filter.kinematics.xi_prior - prior).norm() == 0.0);  // left alone
  applyXiInitOffset(Vec5::Zero(), config);
  CHECK((config.filter.kinematics.xi_prior - prior).norm() == 0.0);
}
