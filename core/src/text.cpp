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

std::string with_commas(unsigned long long n) {
    const std::string s = std::to_string(n);
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
        out += s[i];
    }
    return out;
}

}  // namespace cmd
