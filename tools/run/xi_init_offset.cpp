#include "tools/run/xi_init_offset.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/icr_model.h"

namespace skidvio {

Vec5 parseXiInitOffset(const std::string& text) {
  const auto bad = [&text] {
    return InputError("--xi-init-offset", "expected 5 comma-separated numbers, got '" + text + "'");
  };
  Vec5 v;
  std::stringstream in(text);
  std::string field;
  int i = 0;
  while (std::getline(in, field, ',')) {
    if (i >= 5) throw bad();
    try {
      std::size_t used = 0;
      v(i) = std::stod(field, &used);
      if (used != field.size() || !std::isfinite(v(i))) throw std::invalid_argument("not a finite number");
    } catch (const std::exception&) {
      throw bad();
    }
    ++i;
  }
  // getline drops one trailing empty field: "1,2,3,4,5," has a sixth, empty, number.
  if (i != 5 || (!text.empty() && text.back() == ',')) throw bad();
  return v;
}

void applyXiInitOffset(const Vec5& offset, RunConfig& config) {
  if (offset.isZero()) return;
  const std::string problem = xiProblem(config.filter.kinematics.xi_prior + offset);
  if (!problem.empty()) throw InputError("--xi-init-offset", "the xi prior plus the offset is unusable: " + problem);
  config.filter.kinematics.xi_prior += offset;
  config.base.robot.kinematics.xi_prior += offset;
}

}  // namespace skidvio
