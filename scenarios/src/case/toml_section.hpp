#pragma once
// Reading TOML case files with every key checked (private to the scenarios library).
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/terrain/polygon.hpp"

namespace debrisflow {

// A TOML table that records which keys were read, so unknown keys can be reported.
class Section {
public:
    Section(const toml::table* t, std::string prefix, const std::string& file)
        : t_(t), prefix_(std::move(prefix)), file_(file) {}

    bool present() const { return t_ != nullptr; }
    /// Is the key there? (Asking makes it a known key of the table, for reject_unknown's list.)
    bool has(const std::string& key) const {
        known_.insert(key);
        return t_ && t_->contains(key);
    }

    [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
        throw CaseError(file_ + ": key '" + path(key) + "': expected " + expected);
    }
    /// A key that is present but does not belong (e.g. a parameter the chosen law does not take).
    [[noreturn]] void invalid(const std::string& key, const std::string& why) const {
        throw CaseError(file_ + ": key '" + path(key) + "': " + why);
    }
    std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
    /// The table's name as the messages give it ("release", "surge[0]").
    const std::string& name() const { return prefix_; }

    const toml::node* node(const std::string& key) {
        seen_.insert(key);
        return t_ ? t_->get(key) : nullptr;
    }

    double number(const std::string& key, double lo, double hi, const std::string& unit, const double* def = nullptr,
                  bool lo_open = false) {
        const toml::node* n = node(key);
        if (!n) {
            if (def) return *def;
            fail(key, "a number" + range_text(lo, hi, unit, lo_open) + " (required)");
        }
        double v;
        if (auto d = n->value_exact<double>()) v = *d;
        else if (auto i = n->value_exact<int64_t>()) v = static_cast<double>(*i);
        else fail(key, "a number" + range_text(lo, hi, unit, lo_open) + ", got " + type_name(*n));
        if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo))
            fail(key, "a number" + range_text(lo, hi, unit, lo_open) + ", got " + fmt(v));
        return v;
    }
    double number_or(const std::string& key, double def, double lo, double hi, const std::string& unit,
                     bool lo_open = false) {
        return number(key, lo, hi, unit, &def, lo_open);
    }
    int integer_or(const std::string& key, int def, int lo, int hi) {
        const toml::node* n = node(key);
        if (!n) return def;
        auto i = n->value_exact<int64_t>();
        if (!i || *i < lo || *i > hi)
            fail(key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + describe(*n));
        return static_cast<int>(*i);
    }
    bool boolean_or(const std::string& key, bool def) {
        const toml::node* n = node(key);
        if (!n) return def;
        auto b = n->value_exact<bool>();
        if (!b) fail(key, "true or false, got " + describe(*n));
        return *b;
    }
    std::string string_or(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
        const toml::node* n = node(key);
        if (!n) {
            if (!def.empty()) return def;
            fail(key, "a string (required)");
        }
        auto s = n->value_exact<std::string>();
        if (!s) fail(key, "a string, got " + describe(*n));
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
            fail(key, "one of " + join(allowed) + ", got \"" + *s + "\"");
        return *s;
    }
    // The name of a thing the results name (a section, a structure, a pressure point, a wall): it
    // becomes CSV column headers, HDF5 dataset names and GIS attributes, so a comma, a quote, a
    // slash, a backslash or a control character is refused (a comma broke the run's own CSV, a
    // slash an HDF5 path).
    std::string name_or(const std::string& key, const std::string& def) {
        const std::string n = string_or(key, def, {});
        for (const char ch : n)
            if (ch == ',' || ch == '"' || ch == '/' || ch == '\\' || static_cast<unsigned char>(ch) < 0x20)
                fail(key, "a name without commas, quotes, slashes or control characters (it heads the result files' "
                          "columns and names their datasets), got \"" + n + "\"; a feature of a layer named so can be picked by "
                          "another attribute, name_field = \"...\"");
        return n;
    }
    std::array<double, 3> vec3(const std::string& key, const std::array<double, 3>* def, const std::string& unit) {
        const toml::node* n = node(key);
        if (!n) {
            if (def) return *def;
            fail(key, "an array of 3 numbers [" + unit + "] (required)");
        }
        const toml::array* a = n->as_array();
        if (!a || a->size() != 3) fail(key, "an array of 3 numbers [" + unit + "], got " + describe(*n));
        std::array<double, 3> v{};
        for (std::size_t k = 0; k < 3; ++k) {
            const toml::node& e = *a->get(k);
            if (auto d = e.value_exact<double>()) v[k] = *d;
            else if (auto i = e.value_exact<int64_t>()) v[k] = static_cast<double>(*i);
            else fail(key, "an array of 3 numbers [" + unit + "], got " + describe(*n) + ": element " + std::to_string(k + 1) +
                               " is " + type_name(e));
            if (!std::isfinite(v[k])) fail(key, "finite numbers");
        }
        return v;
    }
    std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& allowed,
                                     const std::vector<std::string>& def) {
        const toml::node* n = node(key);
        if (!n) return def;
        const toml::array* a = n->as_array();
        if (!a) fail(key, allowed.empty() ? std::string("an array of strings") : "an array of strings from " + join(allowed));
        std::vector<std::string> out;
        for (const auto& e : *a) {
            auto s = e.value_exact<std::string>();
            if (!s || (!allowed.empty() && std::find(allowed.begin(), allowed.end(), *s) == allowed.end()))
                fail(key, (allowed.empty() ? std::string("an array of strings") : "an array of strings from " + join(allowed)) +
                              ", got " + describe(*n));
            out.push_back(*s);
        }
        return out;
    }
    /// An array of [x, y] map coordinates [m] with at least min_points points.
    std::vector<Point2> points(const std::string& key, std::size_t min_points) {
        const toml::node* n = node(key);
        const std::string what = "an array of at least " + std::to_string(min_points) + " [x, y] points [m]";
        if (!n) fail(key, what + " (required)");
        const toml::array* a = n->as_array();
        if (!a || a->size() < min_points) fail(key, what + ", got " + describe(*n));
        std::vector<Point2> out;
        for (const auto& e : *a) {
            const toml::array* q = e.as_array();
            const std::string point = "; point " + std::to_string(out.size() + 1) + " is " + describe(e);
            if (!q || q->size() != 2) fail(key, what + point);
            double v[2];
            for (std::size_t k = 0; k < 2; ++k) {
                if (auto d = q->get(k)->value_exact<double>()) v[k] = *d;
                else if (auto i = q->get(k)->value_exact<int64_t>()) v[k] = static_cast<double>(*i);
                else fail(key, what + point);
                if (!std::isfinite(v[k])) fail(key, what + " (finite)" + point);
            }
            out.push_back({v[0], v[1]});
        }
        return out;
    }
    /// An array of integers in [lo, hi] (empty when absent).
    std::vector<int> integers(const std::string& key, int lo, int hi) {
        const toml::node* n = node(key);
        std::vector<int> out;
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(key, "an array of integers");
        for (const auto& e : *a) {
            auto i = e.value_exact<int64_t>();
            if (!i || *i < lo || *i > hi)
                fail(key, "an array of integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
            out.push_back(static_cast<int>(*i));
        }
        return out;
    }
    const std::string& file() const { return file_; }

    /// Throws on any key that was not read.
    void reject_unknown() const {
        if (!t_) return;
        for (const auto& [k, v] : *t_) {
            const std::string key(k.str());
            if (!seen_.count(key)) {
                // every key this table takes: those read and those asked for (alternatives)
                std::set<std::string> all = known_;
                all.insert(seen_.begin(), seen_.end());
                std::string known;
                for (const auto& s : all) known += (known.empty() ? "" : ", ") + s;
                throw CaseError(file_ + ": unknown key '" + path(key) + "' (known keys here: " + known + ")");
            }
        }
    }

    static std::string fmt(double v) {
        std::ostringstream s;
        s << v;
        return s.str();
    }
    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (const auto& e : v) s += (s.empty() ? "\"" : ", \"") + e + "\"";
        return s;
    }

    /// " in [lo, hi] [unit]" (or "(lo, hi]", "> lo", "<= hi"): the range in a message.
    static std::string range_text(double lo, double hi, const std::string& unit, bool lo_open) {
        std::string r;
        if (lo > -1e300 && hi < 1e300) r = std::string(" in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]";
        else if (lo > -1e300) r = std::string(lo_open ? " > " : " >= ") + fmt(lo);
        else if (hi < 1e300) r = " <= " + fmt(hi);
        if (!unit.empty()) r += " [" + unit + "]";
        return r;
    }

private:
    static std::string type_name(const toml::node& n) {
        switch (n.type()) {
            case toml::node_type::string: return "a string";
            case toml::node_type::boolean: return "a boolean";
            case toml::node_type::array: return "an array";
            case toml::node_type::table: return "a table";
            default: return "a value of another type";
        }
    }
    static std::string describe(const toml::node& n) {
        std::ostringstream s;
        if (n.is_string()) s << '"' << *n.value<std::string>() << '"';
        else if (n.is_array()) {  // the array itself (shortened) and its length: what is wrong shows
            std::ostringstream a;
            a << toml::toml_formatter{*n.as_array(), toml::format_flags::none};
            std::string t = a.str();
            for (char& ch : t)
                if (ch == '\n') ch = ' ';
            if (t.size() > 80) t = t.substr(0, 77) + "...";
            s << t << " (" << n.as_array()->size() << (n.as_array()->size() == 1 ? " element)" : " elements)");
        } else if (n.is_table()) s << type_name(n);
        else n.visit([&](auto&& v) { s << v; });
        return s.str();
    }

    const toml::table* t_;
    std::string prefix_;
    const std::string& file_;
    std::set<std::string> seen_;
    mutable std::set<std::string> known_;
};

constexpr double kInf = 1e308;

/// Parses TOML text; a syntax error becomes a CaseError "file:line:column: malformed TOML: ...".
inline toml::table parse_toml(const std::string& text, const std::string& file) {
    // a binary file (a GeoTIFF, a checkpoint) given where a case or matrix file belongs
    if (text.find('\0') != std::string::npos)
        throw CaseError(file + ": not a text file: expected a case or matrix file (TOML text, docs/case-file.md); a DEM or a "
                               "layer is named inside the case file, e.g. [terrain] dem = \"dem.tif\"");
    try {
        return toml::parse(text, file);
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << file << ":" << e.source().begin.line << ":" << e.source().begin.column << ": malformed TOML: " << e.description();
        throw CaseError(s.str());
    }
}

inline Section section(const toml::table& root, const std::string& name, const std::string& file, bool required) {
    const toml::node* n = root.get(name);
    if (!n) {
        if (required) throw CaseError(file + ": missing table [" + name + "]");
        return Section(nullptr, name, file);
    }
    if (!n->is_table()) throw CaseError(file + ": key '" + name + "': expected a table [" + name + "]");
    return Section(n->as_table(), name, file);
}


inline std::vector<const toml::table*> array_of_tables(const toml::table& root, const std::string& name,
                                                const std::string& file) {
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(name);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) throw CaseError(file + ": key '" + name + "': expected an array of tables [[" + name + "]]");
    for (const auto& e : *a) {
        if (!e.is_table()) throw CaseError(file + ": key '" + name + "': expected an array of tables [[" + name + "]]");
        out.push_back(e.as_table());
    }
    return out;
}

}  // namespace debrisflow
