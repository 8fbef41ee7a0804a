#pragma once
// A small patrolled site made in code for the map tests: an extinguisher (present / missing /
// obstructed) and a door (closed / open) on one wall, each inspected from its own stop, with a
// timeline of states so the alerts a patrol must raise are known in advance.
#include <cbostm/core/frame.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm::test {

// The site file: ext_1 expects `present` always; door_1 expects `closed` during 20:00-07:00.
extern const char* const kPatrolSite;

// 2026-01-05T12:00:00Z, a Monday noon (UTC; the tests run with --utc-offset +00:00).
inline constexpr double kPatrolStart = 1767614400.0;

// What the stop of `object` ("ext_1" or "door_1") shows with the object in `label`.
[[nodiscard]] Frame patrol_frame(const std::string& object, const std::string& label, std::uint64_t seed);

// Records `per_label` templates of each trainable label into `store_dir`.
void record_patrol_templates(const Site& site, const std::filesystem::path& store_dir, int per_label);

struct PatrolVisit {
  double stamp;
  std::string object;
  std::string label;
  std::string robot;
};

// Every 5 minutes one visit, alternating ext_1 and door_1, robots r1/r2 in turns. Over 14 h:
// ext_1 missing from +2 h to +4 h and obstructed from +6 h to +7 h, one noisy `missing` frame at
// +1 h; door_1 open from +1 h to +3 h (allowed: daytime) and from +9 h to +11 h (21:00-23:00: not).
[[nodiscard]] std::vector<PatrolVisit> patrol_timeline(int visits = 168);

// Writes each visit as DIR/<robot>_<stamp>.pcd; every third frame also gets a sidecar
// NAME.truth.yaml with stamp, robot and the truth label; the others rely on the file name for
// both the stamp and the robot, so both rules are exercised.
void write_patrol_stream(const std::filesystem::path& dir, const std::vector<PatrolVisit>& visits);

}  // namespace cbostm::test
