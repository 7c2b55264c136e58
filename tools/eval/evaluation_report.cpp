#include "tools/eval/evaluation_report.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/error.h"

namespace skidvio {
namespace {

std::string span(TimeNs first, TimeNs last) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.3f .. %.3f s", toSeconds(first), toSeconds(last));
  return buf;
}

template <typename Samples>
std::string spanOf(const Samples& s) {
  return s.empty() ? std::string("empty") : span(s.front().t_ns, s.back().t_ns);
}

}  // namespace

const char* alignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kPosYaw:
      return "posyaw";
  }
  return "?";
}

Alignment parseAlignment(const std::string& name) {
  for (Alignment a : {Alignment::kSe3, Alignment::kPosYaw, Alignment::kNone}) {
    if (name == alignmentName(a)) return a;
  }
  throw std::invalid_argument("unknown alignment '" + name + "' (expected se3, posyaw or none)");
}

EvaluationReport evaluate(const EvaluationInputs& in, const EvaluationOptions& options) {
  EvaluationReport r;
  r.options = options;
  r.estimate_name = in.estimate_name;
  r.groundtruth_name = in.groundtruth_name;
  r.gps_name = in.gps_name;
  r.xi_estimate_name = in.xi_estimate_name;
  r.xi_truth_name = in.xi_truth_name;
  r.pose_covariance_name = in.pose_covariance_name;
  if (in.estimate.empty()) throw InputError(in.estimate_name, "the estimate has no poses");

  std::vector<Pose> est_poses;
  for (const StampedPose& s : in.estimate) est_poses.push_back(s.T);
  r.estimate_poses = static_cast<int>(in.estimate.size());
  r.estimate_duration_s = toSeconds(in.estimate.back().t_ns - in.estimate.front().t_ns);
  r.estimate_length_m = pathLength(est_poses);
  r.estimate_end_minus_start = in.estimate.back().T.p - in.estimate.front().T.p;

  if (!in.groundtruth.empty()) {
    const AssociatedPoses pairs = associateByTime(in.estimate, in.groundtruth, options.max_diff_s);
    if (pairs.t_ns.size() < 2) {
      throw InputError(in.estimate_name, "only " + std::to_string(pairs.t_ns.size()) + " of " +
                                             std::to_string(in.estimate.size()) + " estimate poses are within " +
                                             std::to_string(options.max_diff_s) + " s of a ground-truth pose of " +
                                             in.groundtruth_name + " (estimate " + spanOf(in.estimate) +
                                             ", ground truth " + spanOf(in.groundtruth) +
                                             "); check the time bases or --max-diff");
    }
    TrajectoryEvaluation t;
    t.associated = static_cast<int>(pairs.t_ns.size());
    GroundtruthExtent extent;
    if (in.groundtruth_extent) {
      extent = *in.groundtruth_extent;
    } else {
      std::vector<Pose> full;
      for (const StampedPose& g : in.groundtruth) full.push_back(g.T);
      extent = {static_cast<int>(in.groundtruth.size()), pathLength(full)};
    }
    t.groundtruth_poses = extent.poses;
    t.groundtruth_length_m = pathLength(pairs.gt);
    t.ate = absoluteTrajectoryError(pairs, options.alignment);
    t.final_drift = finalDrift(pairs);
    t.rpe = relativePoseError(pairs, options.segment_lengths_m);
    t.roll_pitch = rollPitchError(pairs);
    if (t.associated < r.estimate_poses) {
      r.notes.push_back(std::to_string(r.estimate_poses - t.associated) +
                        " estimate poses have no ground-truth pose within max_diff and are not in ATE/RPE");
    }
    // Drift as a percentage of a path of a few steps says nothing (a 2-pose
    // estimate gave "7433 % of length"); it is still printed, with this note.
    const double full_length_m = extent.length_m;
    if (t.groundtruth_length_m < std::max(1.0, 0.1 * full_length_m)) {
      char buf[256];
      std::snprintf(buf, sizeof(buf),
                    "the estimate covers only %.2f m of the ground truth's %.2f m (%d poses): the drift percentage "
                    "and the RPE are not meaningful",
                    t.groundtruth_length_m, full_length_m, t.associated);
      r.notes.push_back(buf);
    }
    for (const RpeSegments& s : t.rpe.lengths) {
      if (s.translation_m.count == 0) {
        char buf[128];
        std::snprintf(buf, sizeof(buf), "RPE %g m: the trajectory is shorter than the segment", s.length_m);
        r.notes.push_back(buf);
      }
    }
    r.trajectory = t;
  } else {
    r.notes.push_back("no ground truth: ATE, RPE, final drift against truth and NEES skipped");
  }

  if (!in.gps.empty()) {
    GpsError g = gpsError(in.estimate, in.gps, options.alignment);
    if (g.count == 0) {
      throw InputError(in.estimate_name, "no GPS stamp of " + in.gps_name + " (" + spanOf(in.gps) +
                                             ") falls inside the estimate (" + spanOf(in.estimate) +
                                             "); check the time bases");
    }
    if (g.skipped > 0) {
      r.notes.push_back(std::to_string(g.skipped) + " GPS samples lie outside the estimate's time span");
    }
    r.gps = g;
  }

  if (!in.xi_estimate.empty() && !in.xi_truth.empty()) {
    XiError x = xiError(in.xi_estimate, in.xi_truth, options.max_diff_s, options.xi_settle_s);
    if (x.count == 0) {
      r.notes.push_back("no xi estimate lies inside the span of the xi truth " + in.xi_truth_name +
                        "; xi error skipped");
    } else {
      if (x.components[0].with_sigma == 0) r.notes.push_back("the xi estimate has no sigma columns: no envelope test");
      r.xi = x;
    }
  } else if (!in.xi_estimate.empty()) {
    r.notes.push_back("no xi truth: xi error skipped");
  }

  if (!in.pose_covariance.empty()) {
    if (in.groundtruth.empty()) {
      r.notes.push_back("pose covariances but no ground truth: NEES skipped");
    } else {
      TrajectoryNees n = trajectoryNees(in.estimate, in.pose_covariance, in.groundtruth, options.max_diff_s);
      if (n.skipped_no_pose > 0) {
        r.notes.push_back(std::to_string(n.skipped_no_pose) +
                          " covariance rows have no estimate pose within max_diff or no truth around them");
      }
      if (n.skipped_singular > 0) {
        r.notes.push_back(std::to_string(n.skipped_singular) + " covariances are not positive definite (skipped)");
      }
      if (n.count > 0) r.nees = n;
    }
  }
  return r;
}

}  // namespace skidvio
