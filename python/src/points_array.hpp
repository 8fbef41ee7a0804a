#pragma once
// A numpy array of points read as a cbostm::FrameView over the array's own memory: no copy of the
// points for float32 arrays, contiguous or strided (docs/python.md, "Arrays and copies").
#include <cbostm/core/frame_view.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace cbostm::python {

namespace py = pybind11;

struct PointsArray {
  py::array array;  // the memory `view` reads (the caller's array, or a float32 copy): keep it while the view is used
  FrameView view;
  bool copied = false;
};

// `points`: N x 3 (unorganised) or H x W x 3 (organised, row-major pixels), x y z in the sensor frame
// (metres, NaN where there is no return). float32 in native byte order at strides a FrameView can
// walk (not negative, a point's x y z before the next point, rows no closer than a row of points)
// is read in place; float64, or float32 at other strides (a transposed array), is copied to float32
// first. A structured array of N or H x W records with fields x, y, z (PointCloud2 style) is read
// in place when those are native float32, else they are copied. TypeError for other dtypes or
// non-arrays, ValueError for other shapes.
[[nodiscard]] PointsArray points_arg(const py::handle& points);

// numpy.asarray(obj): an array as it is, anything else array-like (nested lists, an object with the
// buffer protocol or __array__, such as Open3D's Vector3dVector) as numpy makes it, which may be a
// copy. TypeError naming `what` for what numpy cannot make a numeric array of.
[[nodiscard]] py::array array_arg(const py::handle& obj, const char* what);

}  // namespace cbostm::python
