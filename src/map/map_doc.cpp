#include "map/map_doc.hpp"

#include "util/json.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

namespace cbostm::map_detail {
namespace {

void json(JsonWriter& w, const Doc& d) {
  switch (d.kind) {
    case Doc::Kind::null: w.null(); break;
    case Doc::Kind::boolean: w.value(d.b); break;
    case Doc::Kind::integer: w.value(d.i); break;
    case Doc::Kind::real: w.value(d.d); break;
    case Doc::Kind::text: w.value(d.s); break;
    case Doc::Kind::list:
      w.begin_array();
      for (const auto& e : d.items) json(w, e);
      w.end_array();
      break;
    case Doc::Kind::map:
      w.begin_object();
      for (const auto& [k, e] : d.entries) {
        w.key(k);
        json(w, e);
      }
      w.end_object();
      break;
  }
}

bool scalar(const Doc& d) { return d.kind != Doc::Kind::list && d.kind != Doc::Kind::map; }

void yaml(YAML::Emitter& y, const Doc& d) {
  switch (d.kind) {
    case Doc::Kind::null: y << YAML::Null; break;
    case Doc::Kind::boolean: y << d.b; break;
    case Doc::Kind::integer: y << d.i; break;
    case Doc::Kind::real:
      if (std::isfinite(d.d)) y << d.d;
      else y << YAML::Null;
      break;
    case Doc::Kind::text: y << YAML::DoubleQuoted << d.s; break;
    case Doc::Kind::list:
      // Short lists of numbers or names on one line, as the site file writes them.
      if (std::all_of(d.items.begin(), d.items.end(), scalar)) y << YAML::Flow;
      y << YAML::BeginSeq;
      for (const auto& e : d.items) yaml(y, e);
      y << YAML::EndSeq;
      break;
    case Doc::Kind::map:
      if (d.entries.empty()) y << YAML::Flow;
      y << YAML::BeginMap;
      for (const auto& [k, e] : d.entries) {
        y << YAML::Key << k << YAML::Value;
        yaml(y, e);
      }
      y << YAML::EndMap;
      break;
  }
}

}  // namespace

std::string to_json(const Doc& d) {
  JsonWriter w;
  json(w, d);
  return w.str();
}

std::string to_yaml(const Doc& d) {
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  yaml(y, d);
  return std::string(y.c_str()) + "\n";
}

}  // namespace cbostm::map_detail
