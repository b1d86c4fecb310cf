#pragma once
// The CMD file: a Dataset in HDF5, laid out as cmd_schema/cmd-file.md says.
#include <filesystem>

#include "cmdhub/dataset.hpp"

namespace cmd {

// The schema version this build writes, and the newest it reads. A file of a
// newer version is refused with a message naming both.
constexpr int kCmdSchemaVersion = 1;

// Writes atomically (temporary name, then rename).
void write_cmd_file(const Dataset& data, const std::filesystem::path& path);
// Throws InputError naming the file and the problem.
Dataset read_cmd_file(const std::filesystem::path& path);

}  // namespace cmd
