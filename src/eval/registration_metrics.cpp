#include <cbostm/eval/registration_metrics.hpp>

#include "eval/table.hpp"
#include "util/atomic_file.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace cbostm {
namespace {

// Median and 95th percentile (nearest rank) of the finite values; NaN for none.
std::pair<double, double> median_p95(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {NAN, NAN};
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1)]; };
  return {rank(0.5), rank(0.95)};
}

std::string figure(double v, const char* format) { return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-"; }

}  // namespace

std::string registration_summary(const std::vector<RegistrationObservation>& obs) {
  std::size_t applied = 0;
  std::map<std::string, std::size_t> reasons;
  for (const auto& o : obs) {
    if (o.applied) ++applied;
    else ++reasons[o.reason.substr(0, o.reason.find(" ("))];
  }
  std::string out = fmt::format("Registration: {} of {} test frames corrected\n\n", applied, obs.size());
  eval::Table t;
  t.header = {"Sensor pose error", "before (median / p95)", "after (median / p95)"};
  t.right = {false, true, true};
  auto row = [&](const char* name, auto before, auto after, const char* format) {
    std::vector<double> b, a;
    for (const auto& o : obs) {
      b.push_back(before(o));
      a.push_back(after(o));
    }
    const auto [bm, bp] = median_p95(b);
    const auto [am, ap] = median_p95(a);
    t.rows.push_back({name, figure(bm, format) + " / " + figure(bp, format), figure(am, format) + " / " + figure(ap, format)});
  };
  row("position, truth [cm]", [](const auto& o) { return 100 * o.position_before; },
      [](const auto& o) { return 100 * o.position_after; }, "{:.2f}");
  row("rotation, truth [deg]", [](const auto& o) { return o.rotation_before_deg; },
      [](const auto& o) { return o.rotation_after_deg; }, "{:.3f}");
  row("position, reference [cm]", [](const auto& o) { return 100 * o.position_before_ref; },
      [](const auto& o) { return 100 * o.position_after_ref; }, "{:.2f}");
  row("rotation, reference [deg]", [](const auto& o) { return o.rotation_before_ref_deg; },
      [](const auto& o) { return o.rotation_after_ref_deg; }, "{:.3f}");
  out += t.text();
  if (!reasons.empty()) {
    out += "\nNot corrected:\n";
    for (const auto& [reason, count] : reasons) out += fmt::format("  {} x {}\n", count, reason);
  }
  return out;
}

void write_registration_csv(const std::filesystem::path& path, const std::vector<RegistrationObservation>& obs) {
  auto number = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); };
  std::string text =
      "file,object,robot,applied,reason,fitness,fixed_directions,position_before_m,rotation_before_deg,"
      "position_after_m,rotation_after_deg,position_before_ref_m,rotation_before_ref_deg,position_after_ref_m,"
      "rotation_after_ref_deg\n";
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto& o : obs) {
    text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", quoted(o.file), quoted(o.object), quoted(o.robot),
                        o.applied ? "yes" : "no", quoted(o.reason), number(o.fitness), o.fixed_directions,
                        number(o.position_before), number(o.rotation_before_deg), number(o.position_after),
                        number(o.rotation_after_deg), number(o.position_before_ref), number(o.rotation_before_ref_deg),
                        number(o.position_after_ref), number(o.rotation_after_ref_deg));
  }
  write_file_atomically(path, text);
}

}  // namespace cbostm
