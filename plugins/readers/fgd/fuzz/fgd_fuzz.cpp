// libFuzzer target for the fgd parser: any bytes must either parse or raise
// cmd::InputError; never crash, hang or read out of bounds. Built and run by
// run.sh (clang -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmdhub/error.hpp"
#include "fgd_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        auto f = cmd::fgd::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.xml");
        for (const auto& t : f.dems) (void)cmd::fgd::srs_info(t.srs, "fuzz");
    } catch (const cmd::InputError&) {
        // The expected outcome for malformed input.
    }
    return 0;
}
