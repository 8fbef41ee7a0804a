#pragma once
// The library's answers as the plain Python objects of cbostm/results.py (dataclasses).
#include <cbostm/inspector.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <pybind11/pybind11.h>

#include <string_view>
#include <vector>

namespace cbostm::python {

namespace py = pybind11;

[[nodiscard]] py::object object_result(const ObjectInspection& o, std::string_view file);  // ObjectResult
[[nodiscard]] py::list object_results(const std::vector<ObjectInspection>& objects, std::string_view file);
[[nodiscard]] py::object pose_result(const PoseEstimate& p);                                // Pose
[[nodiscard]] py::object template_result(const Template& t);                               // TemplateInfo
[[nodiscard]] py::object site_object_result(const ObjectSpec& o);                          // SiteObject
[[nodiscard]] py::object robot_result(const RobotSpec& r);                                 // Robot
[[nodiscard]] py::object observation_result(const MapObservation& o);                      // Observation
[[nodiscard]] py::object alert_result(const MapAlert& a);                                  // Alert
[[nodiscard]] py::object map_object_result(const MapObject& o);                            // MapObject

// A Python list of to_result(x) for each x of `items`.
template <typename Items, typename ToResult>
[[nodiscard]] py::list list_of(const Items& items, ToResult to_result) {
  py::list out;
  for (const auto& x : items) out.append(to_result(x));
  return out;
}

}  // namespace cbostm::python
