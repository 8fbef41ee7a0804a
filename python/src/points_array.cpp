#include "points_array.hpp"

#include <fmt/core.h>

#include <cstdint>
#include <limits>
#include <string>

namespace cbostm::python {

namespace {

std::string shape_of(const py::array& a) { return py::str(a.attr("shape")).cast<std::string>(); }

std::uint32_t count_arg(py::ssize_t n, const char* what) {
  if (n > static_cast<py::ssize_t>(std::numeric_limits<std::uint32_t>::max()))
    throw py::value_error(fmt::format("points: {} {} is more than a frame can hold (2^32 - 1)", n, what));
  return static_cast<std::uint32_t>(n);
}

// The view over float32 `a` in place, or nullopt where its strides are not a FrameView's layout.
std::optional<FrameView> view_in_place(const py::array& a) {
  const bool organised = a.ndim() == 3;
  const std::uint32_t height = organised ? count_arg(a.shape(0), "rows") : 1;
  const std::uint32_t width = count_arg(a.shape(organised ? 1 : 0), organised ? "columns" : "points");
  const py::ssize_t coord = a.strides(a.ndim() - 1);
  const py::ssize_t packed = 2 * coord + static_cast<py::ssize_t>(sizeof(float));  // the least a point spans
  // A dimension of size 1 is never stepped along: numpy may give it any stride.
  const py::ssize_t point = width > 1 ? a.strides(organised ? 1 : 0) : std::max(packed, py::ssize_t{0});
  const py::ssize_t row_min = static_cast<py::ssize_t>(width) * point;
  const py::ssize_t row = organised && height > 1 ? a.strides(0) : row_min;
  if (coord < 0 || point < packed || row < row_min) return std::nullopt;
  const auto c = static_cast<std::size_t>(coord);
  return FrameView(a.data(), width, height, PointLayout{static_cast<std::size_t>(point), 0, c, 2 * c},
                   static_cast<std::size_t>(row));
}

}  // namespace

PointsArray points_arg(const py::handle& points) {
  if (!py::isinstance<py::array>(points))
    throw py::type_error(fmt::format("points: expected a numpy array, N x 3 or H x W x 3 float32; got {}",
                                     py::str(py::type::handle_of(points).attr("__name__")).cast<std::string>()));
  PointsArray out{py::reinterpret_borrow<py::array>(points), {}, false};
  const py::dtype dtype = out.array.dtype();
  if (dtype.kind() != 'f' || (dtype.itemsize() != 4 && dtype.itemsize() != 8))
    throw py::type_error(fmt::format("points: dtype {} is neither float32 nor float64",
                                     py::str(static_cast<const py::handle&>(dtype)).cast<std::string>()));
  const py::ssize_t nd = out.array.ndim();
  if (!((nd == 2 || nd == 3) && out.array.shape(nd - 1) == 3))
    throw py::value_error(fmt::format("points: shape {} is neither N x 3 nor H x W x 3", shape_of(out.array)));
  std::optional<FrameView> view;
  if (dtype.itemsize() == 4 && dtype.attr("isnative").cast<bool>()) view = view_in_place(out.array);
  if (!view) {
    out.array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(out.array);
    out.copied = true;
    view = view_in_place(out.array);
  }
  out.view = *view;
  return out;
}

}  // namespace cbostm::python
