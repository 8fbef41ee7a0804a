// cbostm.load_site and cbostm.Site: the site file (docs/site-file.md).
#include "bindings.hpp"
#include "pose_arg.hpp"
#include "results.hpp"
#include "site_arg.hpp"

#include <cbostm/match/site.hpp>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

namespace cbostm::python {

std::shared_ptr<Site> site_arg(const py::handle& site) {
  if (py::isinstance<Site>(site)) return site.cast<std::shared_ptr<Site>>();
  return std::make_shared<Site>(load_site(site.cast<std::filesystem::path>()));
}

void bind_site(py::module_& m) {
  py::class_<Site, std::shared_ptr<Site>>(m, "Site",
                                          "A site file, loaded: the robots that patrol and the objects they inspect. "
                                          "Made by cbostm.load_site(path).")
      .def_property_readonly("path", [](const Site& s) { return s.path; }, "The site file.")
      .def_readonly("world_frame", &Site::world_frame, "The TF frame the areas and robot poses are in.")
      .def_property_readonly(
          "objects", [](const Site& s) { return list_of(s.objects, site_object_result); },
          "The objects, as cbostm.SiteObject, in the file's order.")
      .def_property_readonly(
          "robots", [](const Site& s) { return list_of(s.robots, robot_result); }, "The robots, as cbostm.Robot.")
      .def(
          "object", [](const Site& s, const std::string& id) { return site_object_result(s.object(id)); },
          py::arg("id"), "The object `id`; cbostm.Error listing the known ids for another.")
      .def(
          "sensor_pose",
          [](const Site& s, const std::string& robot, const py::object& base_pose) {
            return matrix_of(s.sensor_pose(robot, pose_arg(base_pose, "base_pose")));
          },
          py::arg("robot"), py::arg("base_pose"),
          "W_T_S = W_T_R @ R_T_S: the sensor's pose in the world (4x4) from the pose of robot `robot`'s base, "
          "W_T_R (4x4, or x, y, z, roll, pitch, yaw in m and degrees), and the sensor's mount in the site file.")
      .def("__repr__", [](const Site& s) {
        return "<cbostm.Site " + s.path.string() + ": " + std::to_string(s.objects.size()) + " objects, " +
               std::to_string(s.robots.size()) + " robots>";
      });

  m.def(
      "load_site", [](const std::filesystem::path& path) { return std::make_shared<Site>(load_site(path)); },
      py::arg("path"),
      "Reads and checks a site file (YAML, docs/site-file.md). Raises cbostm.Error as \"FILE:LINE: KEY: what is "
      "wrong\".");
}

}  // namespace cbostm::python
