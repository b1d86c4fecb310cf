// Linked into every test executable made by cmd_add_test: sets the variables
// tests rely on (unless already set), whether ctest, a debugger or a person
// starts the binary. ctest's ENVIRONMENT property cannot carry several
// variables through gtest_discover_tests, hence this.
#include <cstdlib>

namespace {
struct TestEnvironment {
    TestEnvironment() {
        setenv("CMDHUB_PLUGIN_PATH", CMDHUB_PLUGIN_BUILD_DIR, 0);
        setenv("CMDHUB_SOURCE_DIR", CMDHUB_SOURCE_DIR, 0);
        setenv("CMDHUB_BINARY_DIR", CMDHUB_BINARY_DIR, 0);
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
        setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 0);
    }
} environment;
}  // namespace
