# The Python module `ctp` (pybind11, for Debian's /usr/bin/python3): ctp/__init__.py and the
# compiled ctp._ctp, laid out in build/<config>/python/ctp/ (PYTHONPATH=build/release/python) and
# installed by `cmake --install` into CTP_PYTHON_INSTALL_DIR under the prefix
# (lib/python3.X/dist-packages: on Debian's sys.path for the prefix /usr/local).
set(CTP_PYTHON_OUT ${PROJECT_BINARY_DIR}/python/ctp)
pybind11_add_module(_ctp MODULE NO_EXTRAS src/module.cc src/bind_geometry.cc src/bind_planner.cc src/bind_runs.cc)
target_link_libraries(_ctp PRIVATE ctp_io ctp_eval ctp_maps nlohmann_json::nlohmann_json)
ctp_set_warnings(_ctp)
set_target_properties(_ctp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CTP_PYTHON_OUT})
configure_file(ctp/__init__.py ${CTP_PYTHON_OUT}/__init__.py COPYONLY)

set(CTP_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where the Python package ctp is installed (relative to the prefix)")
install(TARGETS _ctp LIBRARY DESTINATION ${CTP_PYTHON_INSTALL_DIR}/ctp)
install(FILES ctp/__init__.py DESTINATION ${CTP_PYTHON_INSTALL_DIR}/ctp)

if(CTP_BUILD_TESTS)
  # The module's tests and the example script, with Debian's pytest (python3-pytest).
  add_test(NAME Python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CTP_BINARY=$<TARGET_FILE:ctp>;CTP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
