#include "cmdhub/options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cmdhub/error.hpp"
#include "cmdhub/text.hpp"

namespace cmd {
namespace {
std::string real_text(double v) { return to_text(v, 15); }

std::string show_list(const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : " ") + real_text(x);
    return s;
}

std::string kebab(std::string s) {
    for (char& c : s)
        if (c == '_') c = '-';
    return s;
}

const char* const kNotGiven = "not given";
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
    bind({name, "real", real_text(def), help},
         {[this, &t, name](const std::string& v) { t = parse_real(v, owner_ + "." + name); },
          [&t] { return real_text(t); }});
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
    bind({name, "list of real", show_list(def), help},
         {[this, &t, name](const std::string& v) { t = parse_real_list(v, owner_ + "." + name); },
          [&t] { return show_list(t); }});
}

// Optional options: the same parsers; "not given" until set.
void OptionSet::add(const std::string& name, const std::string& help, std::optional<double>& t) {
    t.reset();
    bind({name, "real", "", help, false, true},
         {[this, &t, name](const std::string& v) { t = parse_real(v, owner_ + "." + name); },
          [&t] { return t ? real_text(*t) : kNotGiven; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::optional<int>& t) {
    t.reset();
    bind({name, "integer", "", help, false, true},
         {[this, &t, name](const std::string& v) {
              auto x = parse_integer(v, owner_ + "." + name);
              if (x < INT32_MIN || x > INT32_MAX) throw OptionError(owner_ + "." + name + ": '" + v + "' is out of range");
              t = static_cast<int>(x);
          },
          [&t] { return t ? std::to_string(*t) : kNotGiven; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::optional<std::int64_t>& t) {
    t.reset();
    bind({name, "integer", "", help, false, true},
         {[this, &t, name](const std::string& v) { t = parse_integer(v, owner_ + "." + name); },
          [&t] { return t ? std::to_string(*t) : kNotGiven; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::optional<bool>& t) {
    t.reset();
    bind({name, "bool", "", help, false, true},
         {[this, &t, name](const std::string& v) { t = parse_bool(v, owner_ + "." + name); },
          [&t] { return t ? std::string(*t ? "true" : "false") : kNotGiven; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::optional<std::string>& t) {
    t.reset();
    bind({name, "text", "", help, false, true},
         {[&t](const std::string& v) { t = v; }, [&t] { return t ? *t : kNotGiven; }});
}
void OptionSet::add(const std::string& name, const std::string& help, std::optional<std::vector<double>>& t) {
    t.reset();
    bind({name, "list of real", "", help, false, true},
         {[this, &t, name](const std::string& v) { t = parse_real_list(v, owner_ + "." + name); },
          [&t] { return t ? show_list(*t) : kNotGiven; }});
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

// The declared name `name` stands for: itself; its kebab-case spelling
// (an old snake_case one); or an instance section.NAME.key of section.*.key.
std::optional<OptionSet::Resolved> OptionSet::resolve(const std::string& name) const {
    auto find = [&](const std::string& n, bool old) -> std::optional<Resolved> {
        if (entries_.count(n)) return Resolved{n, "", old};
        const auto a = n.find('.'), b = n.rfind('.');
        if (a != std::string::npos && b != a) {
            const std::string wild = n.substr(0, a) + ".*" + n.substr(b);
            if (entries_.count(wild)) return Resolved{wild, n.substr(a + 1, b - a - 1), old};
        }
        return std::nullopt;
    };
    if (auto r = find(name, false)) return r;
    // The old spelling: every part but an instance's NAME in kebab-case.
    const auto a = name.find('.'), b = name.rfind('.');
    std::string k = kebab(name);
    if (a != std::string::npos && b != a) k = kebab(name.substr(0, a + 1)) + name.substr(a + 1, b - a - 1) + kebab(name.substr(b));
    if (k != name) {
        if (auto r = find(k, true)) return r;
        if (auto r = find(kebab(name), true)) return r;
    }
    return std::nullopt;
}

void OptionSet::set(const std::string& name, const std::string& value) {
    const auto r = resolve(name);
    if (!r) throw OptionError("unknown option '" + owner_ + "." + name + "'; " + valid_list());
    Entry& e = entries_.at(r->entry);
    e.set(r->instance.empty() ? value : r->instance + ":" + value);
    e.given = true;
    if (r->old_spelling) {
        std::string now = r->entry;
        if (!r->instance.empty()) now.replace(now.find(".*."), 3, "." + r->instance + ".");
        const std::string w = owner_ + ": '" + name + "' is the old spelling of '" + now + "'; it will stop working";
        if (std::find(warnings_.begin(), warnings_.end(), w) == warnings_.end()) warnings_.push_back(w);
    }
}

bool OptionSet::given(const std::string& name) const {
    const auto r = resolve(name);
    return r && entries_.at(r->entry).given;
}

std::string OptionSet::names() const {
    std::string s;
    for (std::size_t i = 0; i < infos_.size(); ++i) s += (i ? ", " : "") + infos_[i].name;
    return s;
}

std::string OptionSet::valid_list() const {
    if (infos_.empty()) return owner_ + " takes no options";
    return "valid options of " + owner_ + ": " + names();
}

std::map<std::string, std::string> OptionSet::values() const {
    std::map<std::string, std::string> m;
    for (const auto& [k, e] : entries_) m[k] = e.get();
    return m;
}

}  // namespace cmd
