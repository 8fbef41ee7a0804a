# Python bindings (python/, docs/python.md) with Debian's pybind11-dev, python3-dev and
# python3-numpy. Defines CBOSTM_WITH_PYTHON, ON by default when all are there (and the libraries
# are shared, without sanitizers), and
# CBOSTM_PYTHON_INSTALL_DIR, where `cmake --install` puts the package `cbostm`.
#
# The interpreter: Python3_EXECUTABLE if given, else the first python3 on PATH (then /usr/bin) that
# imports numpy. An interpreter without numpy (a pyenv or venv build first on PATH) would get a
# module that cannot convert a single array, and tests that cannot run.
if(NOT DEFINED Python3_EXECUTABLE)
  string(REPLACE ":" ";" _py_dirs "$ENV{PATH}")
  foreach(dir ${_py_dirs} /usr/bin)
    if(EXISTS "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "import numpy" RESULT_VARIABLE _py_rc OUTPUT_QUIET ERROR_QUIET)
      if(_py_rc EQUAL 0)
        set(Python3_EXECUTABLE "${dir}/python3")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)

set(_py_missing "")
if(NOT Python3_FOUND)
  list(APPEND _py_missing "python3-dev")
endif()
if(NOT pybind11_FOUND)
  list(APPEND _py_missing "pybind11-dev")
endif()
if(Python3_FOUND)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy" RESULT_VARIABLE _py_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _py_rc EQUAL 0)
    list(APPEND _py_missing "python3-numpy (for ${Python3_EXECUTABLE})")
  endif()
endif()
# The module links cbostm's shared libraries (static ones are not built position-independent).
if(NOT BUILD_SHARED_LIBS)
  list(APPEND _py_missing "BUILD_SHARED_LIBS=ON")
endif()
if(_py_missing)
  set(_py_found OFF)
else()
  set(_py_found ON)
endif()
# A sanitized module loads only into an interpreter started with the sanitizer's runtime
# (LD_PRELOAD): off by default in sanitizer builds (tools/sanitize.sh), on if asked for.
set(_py_default ${_py_found})
if(CBOSTM_SANITIZE OR CBOSTM_FUZZ)
  set(_py_default OFF)
endif()
option(CBOSTM_WITH_PYTHON "Build the Python bindings (python/) with pybind11 (default: ON when found)" ${_py_default})
if(CBOSTM_WITH_PYTHON AND _py_missing)
  message(FATAL_ERROR "CBOSTM_WITH_PYTHON is ON but these are missing: ${_py_missing}. "
                      "Run tools/install-deps.sh, or configure with -DCBOSTM_WITH_PYTHON=OFF (docs/python.md).")
endif()
if(CBOSTM_WITH_PYTHON)
  # Debian puts /usr/local/lib/python3.X/dist-packages on sys.path: with the default prefix the
  # installed package imports without PYTHONPATH.
  set(CBOSTM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE STRING "Where `cmake --install` puts the Python package cbostm, relative to the prefix")
  message(STATUS "cbostm: Python bindings on (CBOSTM_WITH_PYTHON, ${Python3_EXECUTABLE} ${Python3_VERSION})")
elseif(_py_missing)
  message(STATUS "cbostm: Python bindings off (not found: ${_py_missing})")
elseif(NOT _py_default)
  message(STATUS "cbostm: Python bindings off (sanitizer build; -DCBOSTM_WITH_PYTHON=ON to build them)")
else()
  message(STATUS "cbostm: Python bindings off (CBOSTM_WITH_PYTHON=OFF)")
endif()
