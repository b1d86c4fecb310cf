#include "cmdhub/options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cmdhub/error.hpp"

namespace cmd {
namespace {
std::string trim(const std::string& s) {
    auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}
std::string fmt(double v) {
    std::ostringstream o;
    o.precision(15);
    o << v;
    return o.str();
}
}  // namespace

double parse_real(const std::string& text, const std::string& what) {
    std::string t = trim(text);
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v))
        throw OptionError(what + ": '" + text + "' is not a finite number");
    return v;
}

std::int64_t parse_integer(const std::string& text, const std::string& what) {
    std::string t = trim(text);
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
        throw OptionError(what + ": '" + text + "' is not an integer");
    return v;
}

bool parse_bool(const std::string& text, const std::string& what) {
    std::string t = trim(text);
    if (t == "1" || t == "true" || t == "yes" || t == "on") return true;
    if (t == "0" || t == "false" || t == "no" || t == "off") return false;
    throw OptionError(what + ": '" + text + "' is not a boolean (true/false)");
}

std::vector<double> parse_real_list(const std::string& text, const std::string& what) {
    std::string t = text;
    for (char& c : t)
        if (c == ',') c = ' ';
    std::istringstream in(t);
    std::vector<double> out;
    std::string tok;
    while (in >> tok) out.push_back(parse_real(tok, what));
    return out;
}

void OptionSet::bind(OptionInfo info, Entry e) {
    if (entries_.count(info.name)) throw Error(owner_ + ": option '" + info.name + "' declared twice");
    entries_[info.name] = std::move(e);
    infos_.push_back(std::move(info));
}

void OptionSet::add(const std::string& name, const std::string& help, double& t, double def) {
    t = def;
    bind({name, "real", fmt(def), help},
         {[this, &t, name](const std::string& v) { t = parse_real(v, owner_ + "." + name); },
          [&t] { return fmt(t); }});
}
void OptionSet::add(const std::string& name, const std::string& help, int& t, int def) {
    t = def;
    bind({name, "integer", std::to_string(def), help},
         {[this, &t, name](const std::string& v) {
              auto x = parse_integer(v, owner_ + "." + name);
              if (x < INT32_MIN || x > INT32_MAX) throw OptionError(owner_ + "." + name + ": '" + v + "' is out of range");
              t = static_cast<int>(x);
          },
          [&t] { return std::to_string(t); }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::int64_t& t, std::int64_t def) {
    t = def;
    bind({name, "integer", std::to_string(def), help},
         {[this, &t, name](const std::string& v) { t = parse_integer(v, owner_ + "." + name); },
          [&t] { return std::to_string(t); }});
}
void OptionSet::add(const std::string& name, const std::string& help, bool& t, bool def) {
    t = def;
    bind({name, "bool", def ? "true" : "false", help},
         {[this, &t, name](const std::string& v) { t = parse_bool(v, owner_ + "." + name); },
          [&t] { return std::string(t ? "true" : "false"); }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::string& t, std::string def) {
    t = def;
    bind({name, "text", def, help}, {[&t](const std::string& v) { t = v; }, [&t] { return t; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::vector<double>& t,
                    std::vector<double> def) {
    t = def;
    auto show = [](const std::vector<double>& v) {
        std::string s;
        for (double x : v) s += (s.empty() ? "" : " ") + fmt(x);
        return s;
    };
    bind({name, "list of real", show(def), help},
         {[this, &t, name](const std::string& v) { t = parse_real_list(v, owner_ + "." + name); },
          [&t, show] { return show(t); }});
}
void OptionSet::add_repeatable(const std::string& name, const std::string& help, std::vector<std::string>& t) {
    t.clear();
    OptionInfo info{name, "text", "", help, true};
    bind(info, {[&t](const std::string& v) { t.push_back(v); },
                [&t] {
                    std::string s;
                    for (const auto& x : t) s += (s.empty() ? "" : "; ") + x;
                    return s;
                }});
}

void OptionSet::set(const std::string& name, const std::string& value) {
    auto it = entries_.find(name);
    if (it == entries_.end())
        throw OptionError("unknown option '" + owner_ + "." + name + "'; " + valid_list());
    it->second.set(value);
    it->second.given = true;
}

bool OptionSet::given(const std::string& name) const {
    auto it = entries_.find(name);
    return it != entries_.end() && it->second.given;
}

std::string OptionSet::valid_list() const {
    if (infos_.empty()) return owner_ + " takes no options";
    std::string s = "valid options of " + owner_ + ": ";
    for (std::size_t i = 0; i < infos_.size(); ++i) s += (i ? ", " : "") + infos_[i].name;
    return s;
}

std::map<std::string, std::string> OptionSet::values() const {
    std::map<std::string, std::string> m;
    for (const auto& [k, e] : entries_) m[k] = e.get();
    return m;
}

}  // namespace cmd
