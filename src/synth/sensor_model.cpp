#include <cbostm/synth/sensor_model.hpp>

#include <cbostm/core/error.hpp>

#include "match/yaml_util.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <string_view>

namespace cbostm::synth {
namespace {

struct Field {
  std::string_view name;
  double lo;
  double hi;
};

// The valid range of each numeric field, in the order of the struct; one table serves validate()
// and the YAML loader.
template <typename F>
void for_each_field(SensorModel& s, F&& f) {
  f(Field{"fov_h_deg", 1.0, 179.0}, s.fov_h_deg);
  f(Field{"fov_v_deg", 1.0, 179.0}, s.fov_v_deg);
  f(Field{"min_range", 0.0, 1000.0}, s.min_range);
  f(Field{"max_range", 0.0, 1000.0}, s.max_range);
  f(Field{"baseline", 1e-4, 10.0}, s.baseline);
  f(Field{"projector_offset", -10.0, 10.0}, s.projector_offset);
  f(Field{"subpixel", 0.0, 1024.0}, s.subpixel);
  f(Field{"noise_k", 0.0, 1.0}, s.noise_k);
  f(Field{"noise_scale", 0.0, 100.0}, s.noise_scale);
  f(Field{"depth_unit", 0.0, 1.0}, s.depth_unit);
  f(Field{"signal_lo", 0.0, 100.0}, s.signal_lo);
  f(Field{"signal_hi", 0.0, 100.0}, s.signal_hi);
  f(Field{"max_incidence_deg", 0.0, 90.0}, s.max_incidence_deg);
  f(Field{"edge_jump", 0.0, 10.0}, s.edge_jump);
  f(Field{"edge_dropout", 0.0, 1.0}, s.edge_dropout);
  f(Field{"edge_flying", 0.0, 1.0}, s.edge_flying);
  f(Field{"thin_px", 0.0, 1000.0}, s.thin_px);
  f(Field{"missing", 0.0, 1.0}, s.missing);
}

}  // namespace

double SensorModel::fx() const { return (width / 2.0) / std::tan(fov_h_deg * std::numbers::pi / 360.0); }
double SensorModel::fy() const { return (height / 2.0) / std::tan(fov_v_deg * std::numbers::pi / 360.0); }

void SensorModel::validate() const {
  if (width < 1 || width > 8192) throw Error(fmt::format("sensor: width: {} is not in 1..8192", width));
  if (height < 1 || height > 8192) throw Error(fmt::format("sensor: height: {} is not in 1..8192", height));
  SensorModel copy = *this;
  for_each_field(copy, [](const Field& f, double& value) {
    if (!std::isfinite(value) || value < f.lo || value > f.hi)
      throw Error(fmt::format("sensor: {}: {} is not in [{}, {}]", f.name, value, f.lo, f.hi));
  });
  if (min_range >= max_range)
    throw Error(fmt::format("sensor: min_range: {} must be below max_range {}", min_range, max_range));
  if (signal_lo > signal_hi)
    throw Error(fmt::format("sensor: signal_lo: {} must not exceed signal_hi {}", signal_lo, signal_hi));
  if (edge_dropout + edge_flying > 1.0)
    throw Error(fmt::format("sensor: edge_dropout + edge_flying = {} exceeds 1", edge_dropout + edge_flying));
}

SensorModel SensorModel::ideal() {
  SensorModel s;
  s.projector_offset = 0.0;
  s.subpixel = 0.0;
  s.noise_scale = 0.0;
  s.depth_unit = 0.0;
  s.signal_lo = 0.0;
  s.signal_hi = 0.0;
  s.max_incidence_deg = 90.0;
  s.edge_dropout = 0.0;
  s.edge_flying = 0.0;
  s.thin_px = 0.0;
  s.missing = 0.0;
  return s;
}

SensorModel load_sensor_model(const std::filesystem::path& path, SensorModel base) {
  const YAML::Node root = yaml::load_file(path);
  const yaml::Reader r(path);
  if (!root.IsMap()) r.fail(root, "sensor", "expected a map of sensor values, e.g. noise_k: 1.4e-3");
  for (const auto& kv : root) {
    const std::string key = r.as_string(kv.first, "sensor");
    bool known = false;
    if (key == "width" || key == "height") {
      const long n = r.as_integer(kv.second, key);
      if (n < 1 || n > 8192) r.fail(kv.second, key, "must be in 1..8192");
      (key == "width" ? base.width : base.height) = static_cast<int>(n);
      known = true;
    }
    for_each_field(base, [&](const Field& f, double& value) {
      if (f.name != key) return;
      const double x = r.as_number(kv.second, key);
      if (!std::isfinite(x) || x < f.lo || x > f.hi) r.fail(kv.second, key, fmt::format("must be in [{}, {}]", f.lo, f.hi));
      value = x;
      known = true;
    });
    if (!known) r.fail(kv.first, key, "unknown sensor value");
  }
  try {
    base.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
  return base;
}

}  // namespace cbostm::synth
