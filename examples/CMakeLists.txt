# The examples as tests (release builds only: an installed package carries no sanitizer flags).
# Interop.CppExampleAgainstInstall installs this build into a fresh prefix and builds and runs
# examples/cpp against it (scripts/check_cpp_example.sh).
add_test(NAME Interop.CppExampleAgainstInstall
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_cpp_example.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Interop.CppExampleAgainstInstall PROPERTIES TIMEOUT 600)
