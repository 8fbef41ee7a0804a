// cbostm.read_frame, and the frame-file reading Inspector.inspect_file and record share.
#include "frame_file.hpp"

#include "bindings.hpp"
#include "pose_arg.hpp"
#include "site_arg.hpp"

#include <cbostm/match/load_frame.hpp>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>

namespace cbostm::python {

Frame read_frame_file(const std::filesystem::path& path, const FrameFileOptions& options, const Site* site) {
  DepthInput input;
  if (options.intrinsics) input.camera = read_camera_intrinsics(*options.intrinsics);
  input.depth_scale = options.depth_scale;
  input.convention = parse_depth_convention(options.depth_convention);
  Frame frame;
  {
    py::gil_scoped_release unlocked;
    frame = load_frame(path, input, site, options.robot.value_or(""));
  }
  frame.source = path.string();
  return frame;
}

namespace {

using namespace py::literals;

// The points as a numpy array that owns them: moved out of the frame, not copied.
py::array points_array(std::vector<Eigen::Vector3f>&& points, std::uint32_t width, std::uint32_t height) {
  auto* owned = new std::vector<Eigen::Vector3f>(std::move(points));
  const py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<Eigen::Vector3f>*>(p); });
  const bool shaped = static_cast<std::size_t>(width) * height == owned->size() && height > 1;
  std::vector<py::ssize_t> shape = shaped ? std::vector<py::ssize_t>{height, width, 3}
                                          : std::vector<py::ssize_t>{static_cast<py::ssize_t>(owned->size()), 3};
  return py::array_t<float>(shape, reinterpret_cast<float*>(owned->data()), owner);
}

py::object read_frame(const std::filesystem::path& path, const py::object& site_or_path,
                      const std::optional<std::string>& robot, const std::optional<std::filesystem::path>& intrinsics,
                      std::optional<double> depth_scale, const std::string& depth_convention) {
  const std::shared_ptr<const Site> site = site_or_path.is_none() ? nullptr : site_arg(site_or_path);
  Frame frame = read_frame_file(path, {intrinsics, depth_scale, depth_convention, robot}, site.get());
  py::object K = py::none();
  if (frame.intrinsics)
    K = py::dict("width"_a = frame.intrinsics->width, "height"_a = frame.intrinsics->height,
                 "fx"_a = frame.intrinsics->fx, "fy"_a = frame.intrinsics->fy, "cx"_a = frame.intrinsics->cx,
                 "cy"_a = frame.intrinsics->cy);
  const py::object stamp = frame.stamp ? py::object(py::float_(*frame.stamp)) : py::object(py::none());
  return py::module_::import("cbostm.results")
      .attr("FrameData")("points"_a = points_array(std::move(frame.points), frame.width, frame.height),
                         "W_T_S"_a = matrix_of(frame.W_T_S), "source"_a = frame.source, "stamp"_a = stamp,
                         "intrinsics"_a = K);
}

}  // namespace

void bind_frame_file(py::module_& m) {
  m.def("read_frame", &read_frame, py::arg("path"), py::kw_only(), py::arg("site") = py::none(),
        py::arg("robot") = py::none(), py::arg("intrinsics") = py::none(), py::arg("depth_scale") = py::none(),
        py::arg("depth_convention") = "linear",
        "Reads a frame file as cboscan does (.pcd, .ply, or a depth image .png .tif .pgm with its camera: the "
        "intrinsics file, else camera_info.yaml beside it, else robot's sensor in `site`, a cbostm.Site or a site "
        "file path) into a cbostm.FrameData: points H x W x 3 (organised) or N x 3 float32, W_T_S (the file's "
        "sensor pose, 4x4), stamp, intrinsics. The points are the library's, handed over, not copied.");
}

}  // namespace cbostm::python
