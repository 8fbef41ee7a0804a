// cbostm.SemanticMap: a patrol's semantic map (docs/semantic-map.md), opened read-only, as Python
// objects. Writing stays with `cboscan patrol`.
#include "bindings.hpp"
#include "results.hpp"

#include <cbostm/map/semantic_map.hpp>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

namespace cbostm::python {

void bind_semantic_map(py::module_& m) {
  using namespace py::literals;
  py::class_<SemanticMap>(m, "SemanticMap",
                          "A semantic map (SQLite, written by cboscan patrol), read-only: it may be read while a "
                          "patrol writes it.")
      .def(py::init([](const std::filesystem::path& path) {
             py::gil_scoped_release unlocked;  // may wait a few seconds for a map being created
             return std::make_unique<SemanticMap>(path, SemanticMap::Access::read_only);
           }),
           py::arg("path"), "Opens the map at `path`; cbostm.Error naming it for a file that is not a map.")
      .def_property_readonly("path", &SemanticMap::path)
      .def_property_readonly("schema_version", &SemanticMap::schema_version)
      .def(
          "objects",
          [](const SemanticMap& map) { return list_of(map.objects(), map_object_result); },
          "Every object of the site with its last observation and open alerts, as cbostm.MapObject.")
      .def(
          "history",
          [](const SemanticMap& map, const std::string& object_id, std::size_t limit) {
            return list_of(map.history(object_id, limit), observation_result);
          },
          py::arg("object_id"), py::arg("limit") = 0,
          "The observations of one object, oldest first (limit > 0: only the newest `limit`), as cbostm.Observation.")
      .def(
          "alerts",
          [](const SemanticMap& map, bool open_only, const std::optional<std::string>& object_id) {
            return list_of(map.alerts(open_only, object_id.value_or("")), alert_result);
          },
          py::arg("open_only") = false, py::arg("object_id") = py::none(),
          "The alerts, oldest first (only the open ones, only one object's), as cbostm.Alert.")
      .def(
          "counts",
          [](const SemanticMap& map) {
            const MapCounts c = map.counts();
            return py::module_::import("cbostm.results")
                .attr("MapCounts")("frames"_a = c.frames, "skipped"_a = c.skipped, "observations"_a = c.observations,
                                   "alerts"_a = c.alerts, "open_alerts"_a = c.open_alerts);
          },
          "How much the map holds, as cbostm.MapCounts.")
      .def("__repr__", [](const SemanticMap& map) { return "<cbostm.SemanticMap " + map.path().string() + ">"; });
}

}  // namespace cbostm::python
