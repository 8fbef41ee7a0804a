// cbostm.TemplateStore and cbostm.Inspector: the one-frame API (include/cbostm/inspector.hpp) on
// numpy arrays, depth images and frame files.
#include "bindings.hpp"
#include "depth_array.hpp"
#include "frame_file.hpp"
#include "points_array.hpp"
#include "pose_arg.hpp"
#include "results.hpp"
#include "site_arg.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/inspector.hpp>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <shared_mutex>

namespace cbostm::python {

namespace {

using namespace py::literals;

// cbostm.TemplateStore: where a store is, and its templates as read by refresh(). An Inspector
// reads the folder into a store of its own: a refresh that reloads a store frees the templates a
// classifier points to, so no two Python objects may share one.
struct PyTemplateStore {
  PyTemplateStore(std::filesystem::path dir, TemplateStore::OnBadFile on_bad) : on_bad(on_bad), listing(dir, on_bad) {}
  TemplateStore::OnBadFile on_bad;
  TemplateStore listing;
};

// The site is shared with the Python Site it came from (nothing changes it); the lock keeps
// refresh() away from inspections running in other Python threads (the GIL is released while they run).
class PyInspector {
 public:
  PyInspector(std::shared_ptr<const Site> site, const std::filesystem::path& dir, TemplateStore::OnBadFile on_bad)
      : site_(std::move(site)), store_(dir, on_bad), inspector_(*site_, store_) {}

  [[nodiscard]] py::list inspect(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                 const std::optional<std::string>& object) const {
    InspectOptions options;
    options.object = object;
    FrameInspection r;
    {
      py::gil_scoped_release unlocked;
      const std::shared_lock lock(mutex_);
      r = inspector_.inspect(frame, W_T_S, options);
    }
    // As cboscan classify: nothing to match with is an error; nothing in view is no objects.
    if (r.status == FrameInspection::Status::no_templates) throw Error(r.message);
    return object_results(r.objects, frame.source);
  }

  bool refresh() {
    py::gil_scoped_release unlocked;
    const std::unique_lock lock(mutex_);
    return inspector_.refresh();
  }

  [[nodiscard]] py::list templates() const {
    const std::shared_lock lock(mutex_);
    return list_of(store_.all(), template_result);
  }

  std::shared_ptr<const Site> site_;
  TemplateStore store_;
  Inspector inspector_;

 private:
  mutable std::shared_mutex mutex_;
};

// An Inspector of `site` over a cbostm.TemplateStore, a folder, or None for templates/ beside the
// site file (as cboscan's default).
std::unique_ptr<PyInspector> make_inspector(const py::handle& site, const py::handle& store) {
  std::shared_ptr<const Site> s = site_arg(site);
  if (py::isinstance<PyTemplateStore>(store)) {
    const auto& given = store.cast<const PyTemplateStore&>();
    return std::make_unique<PyInspector>(s, given.listing.dir(), given.on_bad);
  }
  const std::filesystem::path dir =
      store.is_none() ? s->path.parent_path() / "templates" : store.cast<std::filesystem::path>();
  return std::make_unique<PyInspector>(s, dir, TemplateStore::OnBadFile::fail);
}

constexpr const char* kPoseDoc =
    "W_T_S is the sensor's pose in the world (p_W = W_T_S @ p_S): a 4x4 matrix, or x, y, z, roll, pitch, yaw "
    "(m, degrees) as cboscan's --sensor-pose. Or robot and base_pose (the robot base's pose W_T_R) with the "
    "sensor mount R_T_S of that robot in the site file, as --robot --base-pose. object: only this object, even "
    "if the frame barely shows it (as --object). Returns a list of cbostm.ObjectResult, one per object in view "
    "(empty when none is); raises cbostm.Error when there are no templates to match with.";

}  // namespace

void bind_inspector(py::module_& m) {
  py::class_<PyTemplateStore, std::shared_ptr<PyTemplateStore>>(
      m, "TemplateStore",
      "A folder of recorded templates (docs/templates.md). An Inspector made from it reads the folder itself; "
      "refresh(site) reads it here, to list the templates.")
      .def(py::init([](const std::filesystem::path& dir, bool skip_bad) {
             return std::make_shared<PyTemplateStore>(
                 dir, skip_bad ? TemplateStore::OnBadFile::skip : TemplateStore::OnBadFile::fail);
           }),
           py::arg("dir"), py::arg("skip_bad") = false,
           "The store in folder `dir` (missing or empty: no templates yet). skip_bad: refuse bad template files "
           "(listed in problems) instead of raising cbostm.Error.")
      .def_property_readonly("dir", [](const PyTemplateStore& s) { return s.listing.dir(); })
      .def(
          "refresh", [](PyTemplateStore& s, const Site& site) { return s.listing.refresh(site); }, py::arg("site"),
          "Reads the folder against `site` (again, if a file changed); True if it did. Raises cbostm.Error for a "
          "template that does not fit the site, unless skip_bad.")
      .def_property_readonly(
          "templates", [](const PyTemplateStore& s) { return list_of(s.listing.all(), template_result); },
          "The templates refresh() read, as cbostm.TemplateInfo (empty before it).")
      .def_property_readonly(
          "problems", [](const PyTemplateStore& s) { return s.listing.problems(); },
          "The files refused with skip_bad, and why.")
      .def("__repr__", [](const PyTemplateStore& s) {
        return "<cbostm.TemplateStore " + s.listing.dir().string() + ": " + std::to_string(s.listing.all().size()) +
               " templates read>";
      });

  py::class_<PyInspector>(m, "Inspector",
                          "Classifies every object of a site in a frame against its templates: cboscan classify's "
                          "answers, from numpy arrays or files. inspect* may run in several threads at once.")
      .def(py::init(
               [](const py::object& site, const py::object& store) { return make_inspector(site, store); }),
           py::arg("site"), py::arg("store") = py::none(),
           "site: a cbostm.Site or a site file path. store: a cbostm.TemplateStore, a folder, or None for "
           "templates/ beside the site file. Raises cbostm.Error for a bad site or a template that does not fit it.")
      .def_property_readonly("site", [](const PyInspector& i) { return std::const_pointer_cast<Site>(i.site_); })
      .def_property_readonly(
          "templates_dir", [](const PyInspector& i) { return i.store_.dir(); }, "The template store's folder.")
      .def_property_readonly("templates", &PyInspector::templates,
                             "The templates the inspector matches with, as cbostm.TemplateInfo.")
      .def_property_readonly("template_count", [](const PyInspector& i) { return i.inspector_.template_count(); })
      .def("refresh", &PyInspector::refresh, "Re-reads the template store if a file changed; True if it did.")
      .def(
          "inspect",
          [](const PyInspector& self, const py::object& points, const py::object& W_T_S,
             const std::optional<std::string>& robot, const py::object& base_pose, const std::optional<std::string>& object,
             const py::object& intrinsics, const std::string& source) {
            PointsArray a = points_arg(points);
            a.view.source = source;
            if (!intrinsics.is_none() && a.view.organised())
              a.view.intrinsics = camera_arg(intrinsics, a.view.width(), a.view.height()).K;
            const Eigen::Isometry3d pose =
                sensor_pose_arg(self.site_.get(), W_T_S, robot, base_pose, Eigen::Isometry3d::Identity());
            return self.inspect(a.view, pose, object);
          },
          py::arg("points"), py::arg("W_T_S") = py::none(), py::kw_only(), py::arg("robot") = py::none(),
          py::arg("base_pose") = py::none(), py::arg("object") = py::none(), py::arg("intrinsics") = py::none(),
          py::arg("source") = "",
          (std::string("The objects in view of `points`: a numpy array N x 3 (unorganised) or H x W x 3 (organised, "
                       "pixels row-major), x y z in the sensor frame [m], NaN for no return. float32 is read in place, "
                       "without a copy, contiguous or strided (e.g. the x y z columns of an N x 4 array), and so are "
                       "structured arrays of N or H x W records with float32 fields x, y, z (PointCloud2); float64 and "
                       "layouts a frame cannot walk (transposed, negative strides) are copied to float32 first. "
                       "Without W_T_S, robot or base_pose the points are taken to be in the world frame already. "
                       "intrinsics: the pinhole camera of an organised array (as for inspect_depth; estimated from "
                       "the points without). source: the name in the results' `file` and in messages. ") +
           kPoseDoc)
              .c_str())
      .def(
          "inspect_depth",
          [](const PyInspector& self, const py::object& depth, const py::object& intrinsics,
             std::optional<double> depth_scale, const py::object& W_T_S, const std::optional<std::string>& robot,
             const py::object& base_pose, const std::optional<std::string>& object, const std::string& source) {
            const Frame frame = depth_arg(depth, intrinsics, depth_scale, source);
            const Eigen::Isometry3d pose =
                sensor_pose_arg(self.site_.get(), W_T_S, robot, base_pose, Eigen::Isometry3d::Identity());
            return self.inspect(frame, pose, object);
          },
          py::arg("depth"), py::arg("intrinsics"), py::arg("depth_scale") = py::none(), py::arg("W_T_S") = py::none(),
          py::kw_only(), py::arg("robot") = py::none(), py::arg("base_pose") = py::none(),
          py::arg("object") = py::none(), py::arg("source") = "",
          (std::string("The objects in view of a depth image: a numpy array H x W of uint16 or float32 (float64 is "
                       "copied to float32), 0 or NaN for no return, read in place. intrinsics: a camera file path "
                       "(ROS camera_info YAML, Open3D or BOP JSON), a dict {fx, fy, cx, cy[, width, height]}, a "
                       "tuple (fx, fy, cx, cy), or an object with attributes fx, fy, cx, cy. depth_scale: metres per "
                       "unit; None: the camera file's, else 0.001 for uint16 (millimetres), 1 for float32 (metres). ") +
           kPoseDoc)
              .c_str())
      .def(
          "inspect_file",
          [](const PyInspector& self, const std::filesystem::path& path, const py::object& W_T_S,
             const std::optional<std::string>& robot, const py::object& base_pose, const std::optional<std::string>& object,
             const std::optional<std::filesystem::path>& intrinsics, std::optional<double> depth_scale,
             const std::string& depth_convention) {
            const Frame frame =
                read_frame_file(path, {intrinsics, depth_scale, depth_convention, robot}, self.site_.get());
            const Eigen::Isometry3d pose = sensor_pose_arg(self.site_.get(), W_T_S, robot, base_pose, frame.W_T_S);
            return self.inspect(frame, pose, object);
          },
          py::arg("path"), py::arg("W_T_S") = py::none(), py::kw_only(), py::arg("robot") = py::none(),
          py::arg("base_pose") = py::none(), py::arg("object") = py::none(), py::arg("intrinsics") = py::none(),
          py::arg("depth_scale") = py::none(), py::arg("depth_convention") = "linear",
          (std::string("The objects in view of a frame file (.pcd, .ply, or a depth image .png .tif .pgm with its "
                       "camera: intrinsics file, else camera_info.yaml beside it, else the robot's in the site file), "
                       "as cboscan classify FILE --json answers. Without W_T_S or base_pose, the file's own sensor "
                       "pose (a PCD's VIEWPOINT). depth_convention: linear, tum, sun or nyu (docs/file-formats.md). ") +
           kPoseDoc)
              .c_str())
      .def("__repr__", [](const PyInspector& i) {
        return "<cbostm.Inspector " + i.site_->path.string() + ", " + std::to_string(i.inspector_.template_count()) +
               " templates>";
      });
}

}  // namespace cbostm::python
