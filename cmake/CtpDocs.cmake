# `cmake --build build/release --target docs`: the API reference, from the `///` comments of the
# public headers, with Doxygen (Debian's doxygen package; scripts/build_docs.sh installs it), into
# build/release/docs/html/index.html. Not part of the default build.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME "ctp")
  set(DOXYGEN_PROJECT_NUMBER ${PROJECT_VERSION})
  set(DOXYGEN_PROJECT_BRIEF "Critical-turning-point left turns at unsignalized intersections")
  set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/docs)
  set(DOXYGEN_FILE_PATTERNS *.h)
  set(DOXYGEN_EXCLUDE_PATTERNS */testing/* */test_fixtures.h */*_test.h)
  set(DOXYGEN_STRIP_FROM_PATH ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/docs)
  set(DOXYGEN_STRIP_FROM_INC_PATH ${PROJECT_SOURCE_DIR}/src)
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/api.md)
  set(DOXYGEN_EXTRACT_ALL YES)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_GENERATE_TREEVIEW YES)
  set(DOXYGEN_QUIET YES)
  set(DOXYGEN_WARNINGS NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
  set(DOXYGEN_SOURCE_BROWSER YES)
  set(DOXYGEN_MARKDOWN_SUPPORT YES)
  doxygen_add_docs(docs ${PROJECT_SOURCE_DIR}/src/ctp ${PROJECT_SOURCE_DIR}/docs/api.md
                   COMMENT "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html")
else()
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo "docs: doxygen not found: run bash scripts/build_docs.sh (installs Debian's doxygen)"
    COMMAND ${CMAKE_COMMAND} -E false)
endif()
