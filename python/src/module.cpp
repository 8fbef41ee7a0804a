// The compiled half of the Python package cbostm (docs/python.md).
#include "bindings.hpp"

#include <cbostm/version.hpp>

PYBIND11_MODULE(_cbostm, m) {
  m.doc() = "cbostm's C++ library, bound with pybind11; use it through the package `cbostm`.";
  m.attr("__version__") = CBOSTM_VERSION;
  cbostm::python::bind_error(m);
  cbostm::python::bind_site(m);
  cbostm::python::bind_frame_file(m);
  cbostm::python::bind_inspector(m);
  cbostm::python::bind_record(m);
  cbostm::python::bind_semantic_map(m);
}
