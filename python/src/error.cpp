// cbostm::Error as the Python exception cbostm.Error (a RuntimeError), with the library's
// message as it is: it already names the file, and where known the line and key.
#include "bindings.hpp"

#include <cbostm/core/error.hpp>

namespace cbostm::python {

void bind_error(py::module_& m) {
  auto& error = py::register_exception<cbostm::Error>(m, "Error", PyExc_RuntimeError);
  error.attr("__module__") = "cbostm";
  error.attr("__doc__") =
      "An error of the cbostm library (bad site file, template, frame file, map...). str(e) is the "
      "library's message, naming the file and, where known, the line and key.";
}

}  // namespace cbostm::python
