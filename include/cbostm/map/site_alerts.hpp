#pragma once
// The site-wide anomaly view of a central map (docs/fleet.md): the alerts of several robots about
// the same object and kind that overlap in time are one alert, open from the first raise until the
// last clear, naming every robot that raised or cleared it. The map keeps each robot's alerts row
// for row; this is only how they are read.
#include <cbostm/map/semantic_map.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm {

struct SiteAlert {
  std::string object_id;
  std::string kind;
  double raised = 0.0;            // the first raise [s since the Unix epoch]
  std::optional<double> cleared;  // the last clear; empty while any of them is open
  std::vector<std::string> robots;          // that raised it, first raise first
  std::vector<std::int64_t> alerts;         // the map's alert ids behind it
  std::string detail;                       // of the first raise
};

// `alerts` in any order; the result is ordered by first raise.
[[nodiscard]] std::vector<SiteAlert> site_alerts(std::vector<MapAlert> alerts);

}  // namespace cbostm
