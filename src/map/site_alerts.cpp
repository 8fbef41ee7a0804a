#include <cbostm/map/site_alerts.hpp>

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

namespace cbostm {

std::vector<SiteAlert> site_alerts(std::vector<MapAlert> alerts) {
  std::stable_sort(alerts.begin(), alerts.end(),
                   [](const MapAlert& a, const MapAlert& b) { return std::tie(a.raised, a.id) < std::tie(b.raised, b.id); });
  constexpr double kOpen = std::numeric_limits<double>::infinity();
  std::vector<SiteAlert> out;
  // Per object and kind: the site alert being grown, and when the last of its parts ends.
  std::map<std::pair<std::string, std::string>, std::pair<std::size_t, double>> growing;
  for (const MapAlert& a : alerts) {
    const double end = a.cleared.value_or(kOpen);
    const auto key = std::make_pair(a.object_id, a.kind);
    auto it = growing.find(key);
    // Overlapping: raised before the others ended (an alert touching the end of another is a new one).
    if (it != growing.end() && a.raised < it->second.second) {
      SiteAlert& s = out[it->second.first];
      it->second.second = std::max(it->second.second, end);
      if (std::find(s.robots.begin(), s.robots.end(), a.raised_robot) == s.robots.end()) s.robots.push_back(a.raised_robot);
      s.alerts.push_back(a.id);
      s.cleared = it->second.second == kOpen ? std::nullopt : std::optional<double>(it->second.second);
      continue;
    }
    SiteAlert s{a.object_id, a.kind, a.raised, a.cleared, {a.raised_robot}, {a.id}, a.detail};
    growing[key] = {out.size(), end};
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace cbostm
