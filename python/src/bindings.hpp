#pragma once
// The parts of the module `cbostm._cbostm`, each defined in its own file and called once from
// module.cpp. The Python package cbostm (python/cbostm/__init__.py) re-exports them.
#include <pybind11/pybind11.h>

namespace cbostm::python {

namespace py = pybind11;

void bind_error(py::module_& m);         // error.cpp: cbostm.Error
void bind_site(py::module_& m);          // site.cpp: load_site, Site
void bind_frame_file(py::module_& m);    // frame_file.cpp: read_frame
void bind_inspector(py::module_& m);     // inspector.cpp: TemplateStore, Inspector, classify_file
void bind_record(py::module_& m);        // record.cpp: record
void bind_semantic_map(py::module_& m);  // semantic_map.cpp: SemanticMap

}  // namespace cbostm::python
