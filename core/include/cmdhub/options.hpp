#pragma once
// Plugin options (PDAL's Args idea): each plugin binds its options to its own
// members with a default and help text; the tools route `--<plugin>.<option>
// VALUE` (and, for solvers, the case file's `section.key = value`) here.
// An unknown option is an error that lists the valid ones.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace cmd {

struct OptionInfo {
    std::string name;          // e.g. "d0", or "time.end" for case-file keys
    std::string type;          // "real", "integer", "bool", "text", "list of real", ...
    std::string default_text;  // as shown by --help-plugin
    std::string help;
    bool repeatable = false;   // given several times, each value is kept
};

class OptionSet {
public:
    explicit OptionSet(std::string owner = {}) : owner_(std::move(owner)) {}

    // Bind an option to a member and set the member to its default.
    void add(const std::string& name, const std::string& help, double& target, double def);
    void add(const std::string& name, const std::string& help, int& target, int def);
    void add(const std::string& name, const std::string& help, std::int64_t& target, std::int64_t def);
    void add(const std::string& name, const std::string& help, bool& target, bool def);
    void add(const std::string& name, const std::string& help, std::string& target, std::string def);
    // Whitespace- or comma-separated reals, e.g. "0 0 -9.81" or "0,0,-9.81".
    void add(const std::string& name, const std::string& help, std::vector<double>& target,
             std::vector<double> def);
    // Repeatable text option: every occurrence is appended (e.g. several fluid boxes).
    void add_repeatable(const std::string& name, const std::string& help,
                        std::vector<std::string>& target);

    bool has(const std::string& name) const { return entries_.count(name) != 0; }
    // Set from text; throws OptionError naming owner, option and value.
    void set(const std::string& name, const std::string& value);
    // Was the option given by the user (not left at its default)?
    bool given(const std::string& name) const;
    const std::vector<OptionInfo>& infos() const { return infos_; }
    // "valid options: a, b, c" for error messages.
    std::string valid_list() const;
    // Current values as "name=value" pairs, for reports.
    std::map<std::string, std::string> values() const;
    const std::string& owner() const { return owner_; }

private:
    struct Entry {
        std::function<void(const std::string&)> set;
        std::function<std::string()> get;
        bool given = false;
    };
    void bind(OptionInfo info, Entry e);
    std::string owner_;
    std::vector<OptionInfo> infos_;
    std::map<std::string, Entry> entries_;
};

// Parse helpers shared by every option and config reader.
double parse_real(const std::string& text, const std::string& what);
std::int64_t parse_integer(const std::string& text, const std::string& what);
bool parse_bool(const std::string& text, const std::string& what);
std::vector<double> parse_real_list(const std::string& text, const std::string& what);

}  // namespace cmd
