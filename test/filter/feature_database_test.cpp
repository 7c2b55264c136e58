#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "filter/feature_database.h"

using namespace skidvio;

namespace {

std::vector<std::int64_t> ids(const std::vector<const FeatureTrack*>& tracks) {
  std::vector<std::int64_t> out;
  for (const FeatureTrack* t : tracks) out.push_back(t->id);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("feature database: lost and spanning tracks are taken, reused storage starts empty", "[msckf]") {
  FeatureDatabase db(4);
  for (std::int64_t id = 1; id <= 3; ++id) db.add(id, 10, Vec2(0.1 * id, 0.0));
  db.add(1, 20, Vec2(1.0, 1.0));
  db.add(2, 20, Vec2(2.0, 2.0));
  db.add(2, 20, Vec2(2.5, 2.5));  // same frame: replaces
  std::vector<const FeatureTrack*> taken;
  db.takeLost(20, &taken);
  REQUIRE(ids(taken) == std::vector<std::int64_t>{3});
  CHECK(taken[0]->clone_times == std::vector<TimeNs>{10});
  db.takeObservedAt(10, &taken);
  REQUIRE(ids(taken) == std::vector<std::int64_t>{1, 2, 3});
  const FeatureTrack* two = *std::find_if(taken.begin(), taken.end(), [](const FeatureTrack* t) { return t->id == 2; });
  CHECK(two->clone_times == std::vector<TimeNs>{10, 20});
  CHECK(two->xy.back() == Vec2(2.5, 2.5));
  CHECK(db.size() == 0);
  db.recycleTaken();

  // New ids get the recycled nodes, with nothing of the old tracks in them.
  db.add(7, 30, Vec2(7.0, 0.0));
  db.add(8, 30, Vec2(8.0, 0.0));
  db.add(8, 40, Vec2(8.0, 1.0));
  db.removeCloneTime(30);  // 7 loses its only observation and goes
  REQUIRE(db.size() == 1);
  taken.clear();
  db.takeLost(50, &taken);
  REQUIRE(ids(taken) == std::vector<std::int64_t>{8});
  CHECK(taken[0]->clone_times == std::vector<TimeNs>{40});
  CHECK(taken[0]->xy == std::vector<Vec2>{Vec2(8.0, 1.0)});
  db.recycleTaken();
  db.add(9, 60, Vec2::Zero());
  db.clear();
  CHECK(db.size() == 0);
}
