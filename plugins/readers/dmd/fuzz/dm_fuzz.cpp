// libFuzzer target for the DM reader: any bytes must either parse and map to
// CMD, or raise cmd::InputError; never crash, hang or read out of bounds.
// Built and run by run.sh (clang -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cmdhub/error.hpp"
#include "dm_dataset.hpp"
#include "dm_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        std::vector<cmd::dm::File> files;
        files.push_back(cmd::dm::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.dm"));
        cmd::dm::MapStats st;
        cmd::dm::to_dataset(files, {}, st);
    } catch (const cmd::InputError&) {
        // The expected outcome for malformed input.
    }
    return 0;
}
