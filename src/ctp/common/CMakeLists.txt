add_library(ctp_common INTERFACE)
target_include_directories(ctp_common INTERFACE ${PROJECT_SOURCE_DIR}/src)
