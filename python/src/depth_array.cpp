#include "depth_array.hpp"

#include "points_array.hpp"

#include <cbostm/io/depth_image.hpp>

#include <fmt/core.h>
#include <pybind11/numpy.h>

#include <bit>
#include <cmath>
#include <filesystem>

namespace cbostm::python {

namespace {

double number_arg(const py::handle& v, const char* key) {
  const double x = py::cast<double>(v);
  if (!std::isfinite(x)) throw py::value_error(fmt::format("intrinsics: {} is not finite", key));
  return x;
}

std::uint32_t size_arg(const py::handle& v, const char* key) {
  const long long x = py::cast<long long>(v);
  if (x <= 0 || x > 1000000) throw py::value_error(fmt::format("intrinsics: {} {} is not a sensible image size", key, x));
  return static_cast<std::uint32_t>(x);
}

}  // namespace

DepthCamera camera_arg(const py::handle& k, std::uint32_t width, std::uint32_t height) {
  DepthCamera camera;
  camera.K.width = width;
  camera.K.height = height;
  PinholeIntrinsics& K = camera.K;
  if (py::isinstance<py::str>(k) || py::hasattr(k, "__fspath__")) {
    const py::object path = py::module_::import("os").attr("fspath")(k);
    return read_camera_intrinsics(std::filesystem::path(path.cast<std::string>()));
  }
  if (py::isinstance<py::dict>(k)) {
    const auto d = py::reinterpret_borrow<py::dict>(k);
    for (const char* key : {"fx", "fy", "cx", "cy"})
      if (!d.contains(key)) throw py::value_error(fmt::format("intrinsics: no '{}' (needs fx, fy, cx, cy)", key));
    K.fx = number_arg(d["fx"], "fx");
    K.fy = number_arg(d["fy"], "fy");
    K.cx = number_arg(d["cx"], "cx");
    K.cy = number_arg(d["cy"], "cy");
    if (d.contains("width")) K.width = size_arg(d["width"], "width");
    if (d.contains("height")) K.height = size_arg(d["height"], "height");
  } else if (py::hasattr(k, "fx")) {
    K.fx = number_arg(k.attr("fx"), "fx");
    K.fy = number_arg(k.attr("fy"), "fy");
    K.cx = number_arg(k.attr("cx"), "cx");
    K.cy = number_arg(k.attr("cy"), "cy");
  } else if (py::isinstance<py::sequence>(k) && py::len(k) == 4) {
    const auto s = py::reinterpret_borrow<py::sequence>(k);
    K.fx = number_arg(s[0], "fx");
    K.fy = number_arg(s[1], "fy");
    K.cx = number_arg(s[2], "cx");
    K.cy = number_arg(s[3], "cy");
  } else {
    throw py::type_error("intrinsics: expected a camera file path, a dict or an object with fx, fy, cx, cy, "
                         "or a sequence (fx, fy, cx, cy)");
  }
  return camera;
}

Frame depth_arg(const py::handle& depth, const py::handle& intrinsics, std::optional<double> depth_scale,
                const std::string& source) {
  py::array a = array_arg(depth, "depth");
  if (a.ndim() != 2)
    throw py::value_error(fmt::format("depth: shape {} is not H x W", py::str(a.attr("shape")).cast<std::string>()));
  const py::dtype dtype = a.dtype();
  const bool u16 = dtype.kind() == 'u' && dtype.itemsize() == 2;
  if (!u16 && dtype.kind() != 'f')
    throw py::type_error(fmt::format("depth: dtype {} is neither uint16 nor float32",
                                     py::str(static_cast<const py::handle&>(dtype)).cast<std::string>()));
  // Rows read in place need their pixels next to one another, in the host's byte order.
  const auto item = static_cast<py::ssize_t>(u16 ? 2 : 4);
  const bool in_place = dtype.itemsize() == item && dtype.attr("isnative").cast<bool>() && a.strides(1) == item &&
                        a.strides(0) >= a.shape(1) * item;
  if (!in_place) {
    if (u16) a = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(a);
    else a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  }
  const auto width = static_cast<std::uint32_t>(a.shape(1));
  const auto height = static_cast<std::uint32_t>(a.shape(0));
  const DepthCamera camera = camera_arg(intrinsics, width, height);
  const DepthImageView image{static_cast<const std::uint8_t*>(a.data()), width, height,
                             static_cast<std::size_t>(height > 1 ? a.strides(0) : a.shape(1) * item),
                             u16 ? DepthPixel::u16 : DepthPixel::f32, std::endian::native == std::endian::big};
  const double scale = depth_scale ? *depth_scale : camera.depth_scale.value_or(u16 ? 0.001 : 1.0);
  if (!(scale > 0) || !std::isfinite(scale)) throw py::value_error("depth_scale: must be a positive number");
  py::gil_scoped_release unlocked;
  return depth_to_frame(image, camera.K, scale, source);
}

}  // namespace cbostm::python
