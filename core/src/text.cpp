#include "cmdhub/text.hpp"

#include <fmt/format.h>

namespace cmd {

std::string trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t\r\n");
    return std::string(s.substr(b, e - b + 1));
}

std::string to_text(double v, int significant) { return fmt::format("{:.{}g}", v, significant); }

std::string to_fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

}  // namespace cmd
