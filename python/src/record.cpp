// cbostm.record: labelled templates of one object into a store, as `cboscan record` stores them
// (all of one call's files or none, docs/templates.md#batches).
#include "bindings.hpp"
#include "frame_file.hpp"
#include "points_array.hpp"
#include "pose_arg.hpp"
#include "results.hpp"
#include "site_arg.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/pose/object_pose.hpp>

#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

namespace cbostm::python {

namespace {

using namespace py::literals;

void warn(const std::string& message) {
  if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
}

// One frame argument, a path or a numpy array of points, as a Frame with the sensor pose to use.
std::pair<Frame, Eigen::Isometry3d> frame_arg(const py::handle& item, std::size_t index, const Site& site,
                                              const FrameFileOptions& file_options, const py::handle& W_T_S,
                                              const std::optional<std::string>& robot, const py::handle& base_pose) {
  if (py::isinstance<py::array>(item)) {
    const PointsArray a = points_arg(item);
    Frame frame = to_frame(a.view);  // record_template reads a Frame: the points are copied
    frame.source = fmt::format("array {}", index);
    return {std::move(frame), sensor_pose_arg(&site, W_T_S, robot, base_pose, Eigen::Isometry3d::Identity())};
  }
  const auto path = item.cast<std::filesystem::path>();
  Frame frame = read_frame_file(path, file_options, &site);
  const Eigen::Isometry3d pose = sensor_pose_arg(&site, W_T_S, robot, base_pose, frame.W_T_S);
  return {std::move(frame), pose};
}

py::list record(const py::object& site_or_path, const std::string& object_id, const std::string& label,
                const py::object& frames, const std::optional<std::filesystem::path>& templates, const py::object& W_T_S,
                const std::optional<std::string>& robot, const py::object& base_pose, bool reference,
                const std::optional<std::filesystem::path>& intrinsics, std::optional<double> depth_scale,
                const std::string& depth_convention) {
  const std::shared_ptr<const Site> site = site_arg(site_or_path);
  const ObjectSpec& object = site->object(object_id);
  const TemplateStore store(templates ? *templates : site->path.parent_path() / "templates");
  const FrameFileOptions file_options{intrinsics, depth_scale, depth_convention, robot};
  const py::module_ time = py::module_::import("time");
  const auto now = time.attr("strftime")("%Y-%m-%dT%H:%M:%SZ", time.attr("gmtime")()).cast<std::string>();

  // One frame (a path or an array) or a sequence of them.
  const bool one = py::isinstance<py::array>(frames) || py::isinstance<py::str>(frames) || py::hasattr(frames, "__fspath__");
  py::list items;
  if (one) items.append(frames);
  else items = py::list(py::reinterpret_borrow<py::object>(frames));
  // Every frame read and checked before anything is written: a bad one leaves the store as it was.
  std::vector<Template> recorded;
  std::vector<std::vector<Eigen::Vector3f>> crops;
  for (std::size_t i = 0; i < items.size(); ++i) {
    auto [frame, pose] = frame_arg(items[i], i, *site, file_options, W_T_S, robot, base_pose);
    recorded.push_back(record_template(frame, pose, object, label, robot.value_or(""), now));
    if (recorded.back().points < object.min_area_points)  // as cboscan record warns
      warn(fmt::format("{}: only {} points in the area of {} (min_area_points {})", frame.source,
                       recorded.back().points, object.id, object.min_area_points));
    if (!reference) continue;
    crops.push_back(crop_to_area(frame, pose, object.area));
    if (crops.back().size() < 10)
      throw Error(fmt::format("{}: reference: only {} points in the area of {}", frame.source, crops.back().size(),
                              object.id));
  }
  TemplateBatch batch(store.dir());
  for (const std::string& note : batch.recovered()) warn(note);  // what a dead recording left, repaired
  std::vector<std::filesystem::path> files;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    Template& t = recorded[i];
    files.push_back(store.path_for(t));
    if (reference) {  // the cloud first, so that a template never names a missing file
      t.reference = batch.stage(reference_cloud_file(files.back()));
      write_reference_cloud(t.reference, crops[i], object.area.W_T_A());
    }
    write_template_file(batch.stage(files.back()), t);
  }
  batch.commit();
  py::list out;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    recorded[i].file = files[i];
    if (reference) recorded[i].reference = reference_cloud_file(files[i]);
    out.append(template_result(recorded[i]));
  }
  return out;
}

}  // namespace

void bind_record(py::module_& m) {
  m.def("record", &record, py::arg("site"), py::arg("object"), py::arg("label"), py::arg("frames"),
        py::arg("templates") = py::none(), py::kw_only(), py::arg("W_T_S") = py::none(), py::arg("robot") = py::none(),
        py::arg("base_pose") = py::none(), py::arg("reference") = false, py::arg("intrinsics") = py::none(),
        py::arg("depth_scale") = py::none(), py::arg("depth_convention") = "linear",
        "Records templates of `object` labelled `label` (one of its labels) into the store `templates` (a folder; "
        "None: templates/ beside the site file), as cboscan record does. site: a cbostm.Site or a site file path. "
        "frames: a frame file path, a numpy array of points (N x 3 or H x W x 3, as Inspector.inspect reads them; "
        "copied), or a list of them. W_T_S, robot, "
        "base_pose: as for Inspector.inspect (files default to their own sensor pose, arrays to the world frame). "
        "reference: also keep the area's points beside each template for pose estimation. Every frame is read "
        "before anything is written, and the templates are stored all together or not at all. Returns the "
        "templates as cbostm.TemplateInfo, with their files.");
}

}  // namespace cbostm::python
