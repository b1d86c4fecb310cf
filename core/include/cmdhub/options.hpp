#pragma once
// Plugin options (PDAL's Args idea): each plugin binds its options to its own
// members with a default and help text; the tools route `--<plugin>.<option>
// VALUE` (and, for solvers, the case file's `section.key = value`) here.
// An unknown option is an error that lists the valid ones.
//
// Conventions (issue 15), for every plugin:
//
// * Names are kebab-case: "grid-spacing", "fluid-box", "time.output-every"
//   (a solver's case-file keys are "section.key"). A name's snake_case
//   spelling ("time.output_every" for "time.output-every") is taken too, with
//   a one-line deprecation warning (warnings()), so that a plugin can rename
//   a snake_case option to kebab-case without breaking its users' files:
//   declare the kebab-case name, nothing else.
//
// * An option that may be left out has no made-up value standing for "not
//   given" (a 0 that means "automatic" cannot then be asked for): bind it to
//   a std::optional, which stays std::nullopt unless the user gives it, and
//   say in the help what happens then. --help-plugin shows it as
//   "(optional)" instead of a default:
//
//       std::optional<double> wall_top_;
//       o.add("wall-top", "top of the walls, m; not given: 2 d0 above the highest ground", wall_top_);
//       ...
//       const double top = wall_top_ ? *wall_top_ : ground_max + 2 * d0;
//
// * Per-instance options: a name "section.*.key" takes "section.NAME.key"
//   (e.g. a case file's [boundary.2] velocity = ...) and is handed the value
//   as "NAME:value". Declare it with add_repeatable.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cmd {

struct OptionInfo {
    std::string name;          // e.g. "d0", or "time.end" for case-file keys
    std::string type;          // "real", "integer", "bool", "text", "list of real", ...
    std::string default_text;  // as shown by --help-plugin (empty for optional ones)
    std::string help;
    bool repeatable = false;   // given several times, each value is kept
    bool optional = false;     // may be left out; its target is then std::nullopt
};

class OptionSet {
public:
    explicit OptionSet(std::string owner = {}) : owner_(std::move(owner)) {}
    OptionSet(const OptionSet&) = delete;  // the setters refer to this set
    OptionSet& operator=(const OptionSet&) = delete;

    // Bind an option to a member and set the member to its default.
    void add(const std::string& name, const std::string& help, double& target, double def);
    void add(const std::string& name, const std::string& help, int& target, int def);
    void add(const std::string& name, const std::string& help, std::int64_t& target, std::int64_t def);
    void add(const std::string& name, const std::string& help, bool& target, bool def);
    void add(const std::string& name, const std::string& help, std::string& target, std::string def);
    // Whitespace- or comma-separated reals, e.g. "0 0 -9.81" or "0,0,-9.81".
    void add(const std::string& name, const std::string& help, std::vector<double>& target,
             std::vector<double> def);
    // Optional options: the target is std::nullopt until the option is given.
    void add(const std::string& name, const std::string& help, std::optional<double>& target);
    void add(const std::string& name, const std::string& help, std::optional<int>& target);
    void add(const std::string& name, const std::string& help, std::optional<std::int64_t>& target);
    void add(const std::string& name, const std::string& help, std::optional<bool>& target);
    void add(const std::string& name, const std::string& help, std::optional<std::string>& target);
    void add(const std::string& name, const std::string& help, std::optional<std::vector<double>>& target);
    // Repeatable text option: every occurrence is appended (e.g. several fluid boxes).
    void add_repeatable(const std::string& name, const std::string& help,
                        std::vector<std::string>& target);

    // Is `name` an option of this set: declared, its snake_case spelling, or
    // an instance of a per-instance option?
    bool has(const std::string& name) const { return resolve(name).has_value(); }
    // Set from text; throws OptionError naming owner, option and value. An
    // old spelling is noted in warnings().
    void set(const std::string& name, const std::string& value);
    // Was the option given by the user (not left at its default)?
    bool given(const std::string& name) const;
    const std::vector<OptionInfo>& infos() const { return infos_; }
    // "valid options: a, b, c" for error messages.
    std::string valid_list() const;
    // The declared names, comma-separated.
    std::string names() const;
    // Current values as "name=value" pairs, for reports ("not given" for an
    // optional option left out).
    std::map<std::string, std::string> values() const;
    const std::string& owner() const { return owner_; }
    // One line per old spelling used, e.g. "<owner>: 'time.output_every' is
    // the old spelling of 'time.output-every'; it will stop working", for the
    // tool to print.
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    struct Entry {
        std::function<void(const std::string&)> set;
        std::function<std::string()> get;
        bool given = false;
    };
    struct Resolved {
        std::string entry;     // the declared name
        std::string instance;  // NAME of section.NAME.key for a per-instance option, else empty
        bool old_spelling = false;
    };
    std::optional<Resolved> resolve(const std::string& name) const;
    void bind(OptionInfo info, Entry e);
    std::string owner_;
    std::vector<OptionInfo> infos_;
    std::map<std::string, Entry> entries_;
    std::vector<std::string> warnings_;
};

// Parse helpers shared by every option and config reader.
double parse_real(const std::string& text, const std::string& what);
std::int64_t parse_integer(const std::string& text, const std::string& what);
bool parse_bool(const std::string& text, const std::string& what);
std::vector<double> parse_real_list(const std::string& text, const std::string& what);

}  // namespace cmd
