// libFuzzer target for the plateau parser: any bytes must either parse or
// raise cmd::InputError; never crash, hang or read out of bounds. Built and
// run by run.sh (clang -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmdhub/error.hpp"
#include "plateau_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        auto f = cmd::plateau::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.gml");
        (void)cmd::plateau::epsg_of_srs_name(f.srs_name);
    } catch (const cmd::InputError&) {
        // The expected outcome for malformed input.
    }
    return 0;
}
