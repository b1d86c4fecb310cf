#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace cmd {

// Expands folders to the files in them whose names end with one of
// `extensions` (case-insensitive; sorted), keeps files as given. Throws
// InputError for a path that does not exist or a folder with no such file.
std::vector<std::filesystem::path> expand_inputs(const std::vector<std::filesystem::path>& inputs,
                                                 const std::vector<std::string>& extensions);

}  // namespace cmd
