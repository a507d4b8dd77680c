# Finds what the Python module (python/) needs: Debian's /usr/bin/python3 (not whichever python3
# comes first on PATH) with its headers, and pybind11 (python3-pybind11, pybind11-dev). Sets
# CTP_PYTHON_FOUND; when set, every library is built position-independent (the module is a shared
# library that links them).
set(CTP_PYTHON_FOUND OFF)
if(CTP_BUILD_PYTHON AND NOT CTP_SANITIZE)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(CTP_PYTHON_FOUND ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    message(STATUS "ctp: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "ctp: no Python module (needs ${Python_EXECUTABLE} with python3-dev, python3-pybind11 and pybind11-dev)")
  endif()
endif()
