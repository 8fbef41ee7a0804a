#pragma once
// A site as Python passes it: a cbostm.Site, or the path of a site file to load.
#include <cbostm/match/site.hpp>

#include <pybind11/pybind11.h>

#include <memory>

namespace cbostm::python {

namespace py = pybind11;

// Raises cbostm.Error as load_site does for a bad file.
[[nodiscard]] std::shared_ptr<Site> site_arg(const py::handle& site);

}  // namespace cbostm::python
