add_executable(ctp main.cc cmd_paths.cc)
target_link_libraries(ctp PRIVATE ctp_io ctp_intersection ctp_viz CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
ctp_set_warnings(ctp)
set_target_properties(ctp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
