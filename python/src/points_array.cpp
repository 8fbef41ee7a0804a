#include "points_array.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>

namespace cbostm::python {

namespace {

using namespace py::literals;

std::string shape_of(const py::array& a) { return py::str(a.attr("shape")).cast<std::string>(); }

std::uint32_t count_arg(py::ssize_t n, const char* what) {
  if (n > static_cast<py::ssize_t>(std::numeric_limits<std::uint32_t>::max()))
    throw py::value_error(fmt::format("points: {} {} is more than a frame can hold (2^32 - 1)", n, what));
  return static_cast<std::uint32_t>(n);
}

// A view of `a` in place: its first `point_dims` dimensions are the points (1: N, 2: H x W), x y z
// the float32s at `offsets` from a point's start; nullopt where a FrameView cannot walk the strides.
std::optional<FrameView> view_over(const py::array& a, py::ssize_t point_dims, const std::array<py::ssize_t, 3>& offsets) {
  const bool organised = point_dims == 2;
  const std::uint32_t height = organised ? count_arg(a.shape(0), "rows") : 1;
  const std::uint32_t width = count_arg(a.shape(point_dims - 1), organised ? "columns" : "points");
  const py::ssize_t span = *std::max_element(offsets.begin(), offsets.end()) + py::ssize_t{sizeof(float)};
  // A dimension of size 1 is never stepped along: numpy may give it any stride.
  const py::ssize_t point = width > 1 ? a.strides(point_dims - 1) : span;
  const py::ssize_t row_min = static_cast<py::ssize_t>(width) * point;
  const py::ssize_t row = organised && height > 1 ? a.strides(0) : row_min;
  if (*std::min_element(offsets.begin(), offsets.end()) < 0 || point < span || row < row_min) return std::nullopt;
  const PointLayout layout{static_cast<std::size_t>(point), static_cast<std::size_t>(offsets[0]),
                           static_cast<std::size_t>(offsets[1]), static_cast<std::size_t>(offsets[2])};
  return FrameView(a.data(), width, height, layout, static_cast<std::size_t>(row));
}

bool native_float32(const py::handle& dtype) {
  const auto d = py::reinterpret_borrow<py::dtype>(dtype);
  return d.kind() == 'f' && d.itemsize() == 4 && d.attr("isnative").cast<bool>();
}

// A structured array with fields x, y, z (a PointCloud2's or pcl::PointXYZI's records, as ros_numpy
// gives them): N or H x W records, read in place when the three are native float32.
PointsArray structured_points(const py::array& a) {
  const py::dict fields = a.dtype().attr("fields");
  for (const char* name : {"x", "y", "z"})
    if (!fields.contains(name))
      throw py::value_error(fmt::format("points: a structured array needs fields x, y, z; it has {}",
                                        py::str(a.dtype().attr("names")).cast<std::string>()));
  if (a.ndim() != 1 && a.ndim() != 2)
    throw py::value_error(fmt::format("points: shape {} of records is neither N nor H x W", shape_of(a)));
  std::array<py::ssize_t, 3> offsets{};
  bool floats = true;
  for (int k = 0; k < 3; ++k) {
    const py::tuple field = fields[py::str(std::string(1, static_cast<char>('x' + k)))];
    floats = floats && native_float32(field[0]);
    offsets[static_cast<std::size_t>(k)] = field[1].cast<py::ssize_t>();
  }
  if (floats)
    if (auto view = view_over(a, a.ndim(), offsets)) return {a, *view, false};
  // Another type or layout: x y z stacked into a float32 array of their own.
  const py::module_ np = py::module_::import("numpy");
  const py::array xyz = np.attr("stack")(py::make_tuple(a[py::str("x")], a[py::str("y")], a[py::str("z")]),
                                         "axis"_a = -1, "dtype"_a = np.attr("float32"));
  return {xyz, *view_over(xyz, a.ndim(), {0, 4, 8}), true};
}

}  // namespace

py::array array_arg(const py::handle& obj, const char* what) {
  if (py::isinstance<py::array>(obj)) return py::reinterpret_borrow<py::array>(obj);
  const std::string type = py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
  py::object a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (const py::error_already_set&) {
    a = py::none();
  }
  if (a.is_none() || py::str(a.attr("dtype").attr("kind")).cast<std::string>() == "O")
    throw py::type_error(fmt::format("{}: expected a numpy array; got {}", what, type));
  return a;
}

PointsArray points_arg(const py::handle& points) {
  PointsArray out{array_arg(points, "points"), {}, false};
  const py::dtype dtype = out.array.dtype();
  if (!dtype.attr("names").is_none()) return structured_points(out.array);
  if (dtype.kind() != 'f' || (dtype.itemsize() != 4 && dtype.itemsize() != 8))
    throw py::type_error(fmt::format("points: dtype {} is neither float32 nor float64",
                                     py::str(static_cast<const py::handle&>(dtype)).cast<std::string>()));
  const py::ssize_t nd = out.array.ndim();
  if (!((nd == 2 || nd == 3) && out.array.shape(nd - 1) == 3))
    throw py::value_error(fmt::format("points: shape {} is neither N x 3 nor H x W x 3", shape_of(out.array)));
  // x y z along the last dimension, `c` bytes apart.
  const auto in_place = [&] {
    const py::ssize_t c = out.array.strides(nd - 1);
    return view_over(out.array, nd - 1, {0, c, 2 * c});
  };
  std::optional<FrameView> view;
  if (native_float32(dtype)) view = in_place();
  if (!view) {
    out.array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(out.array);
    out.copied = true;
    view = in_place();
  }
  out.view = *view;
  return out;
}

}  // namespace cbostm::python
