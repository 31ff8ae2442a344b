#pragma once
// Strict reading of one TOML table: every key asked for is remembered, finish() rejects the rest;
// errors name the file, the line and the key and say what is accepted (exit code 2).
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "rotor3d/core/error.hpp"

namespace rotor3d {

inline std::string tomlTypeName(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        default: return "a date/time";
    }
}

// Documentation hook (docs/case-keys.md, `rotor3d keys`): while a KeyRecorder is installed on the
// calling thread, every key a reader asks for is reported with its type, default, accepted values and
// unit. None is installed in a normal run (nullptr), so reading is unchanged.
struct KeyUse {
    std::string table;       // qualified table ("" top level, "material[0]", "mesh.stations")
    std::string key;
    std::string type;        // number | integer | boolean | string | array | table | "" (raw read)
    std::string fallback;    // the default as text, "required", or "" (not known to the reader)
    std::string accepted;    // accepted values or range
    std::string unit;
    std::string value;       // the value read, for string keys (kind discriminators)
    bool typed = false;      // false: a raw get()/has() whose checks live in the calling reader
    const toml::node* node = nullptr;  // the value in the case (nullptr: absent)
};

class KeyRecorder {
public:
    virtual ~KeyRecorder() = default;
    virtual void use(const KeyUse& key) noexcept = 0;
};

// The recorder of this thread (nullptr: none); set only by the key-reference generator.
inline KeyRecorder*& activeKeyRecorder() {
    static thread_local KeyRecorder* recorder = nullptr;
    return recorder;
}

// Reads one TOML table, remembering every key asked for; finish() rejects the rest.
class TableReader {
public:
    TableReader(const toml::table& table, std::string prefix, std::string file)
        : table_(table), prefix_(std::move(prefix)), file_(std::move(file)) {}

    [[noreturn]] void fail(const toml::node* node, const std::string& key, const std::string& what) const {
        const toml::source_region& where = node ? node->source() : table_.source();
        // A value merged in from another file (a [[blade]] overlay) names that file.
        const std::string& file = where.path && !where.path->empty() ? *where.path : file_;
        throw InputError(fmt::format("{}:{}: key '{}': {}", file, static_cast<int>(where.begin.line), qualified(key), what));
    }
    const std::string& file() const { return file_; }
    std::string qualified(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

    const toml::node* get(const std::string& key) {
        seen_.insert(key);
        const toml::node* n = table_.get(key);
        if (activeKeyRecorder()) record(key, "", "", "", "", false, n);
        return n;
    }
    bool has(const std::string& key) const {
        if (activeKeyRecorder()) record(key, "", "", "", "", false, table_.get(key));
        return table_.contains(key);
    }

    const toml::node& required(const std::string& key, const std::string& accepted) {
        const toml::node* n = get(key);
        if (activeKeyRecorder()) record(key, n ? tomlKind(*n) : "", "required", accepted, "", false, n);
        if (!n) fail(nullptr, key, "missing; accepted: " + accepted);
        return *n;
    }

    double number(const toml::node& n, const std::string& key, const std::string& accepted) const {
        if (activeKeyRecorder()) {  // the key's own value, or an item of the key's array
            const toml::node* value = table_.get(key);
            if (value == &n) record(key, "number", "", accepted, "", false, &n);
            else if (value && value->is_array()) record(key, "array", "", "numbers: " + accepted, "", false, value);
        }
        if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
            if (!std::isfinite(*v)) fail(&n, key, "must be finite; accepted: " + accepted);
            return *v;
        }
        fail(&n, key, "expected a number, got " + tomlTypeName(n) + "; accepted: " + accepted);
    }

    // A number with an accepted range [lo, hi] (open at lo when lo_open).
    double number(const std::string& key, std::optional<double> fallback, double lo, double hi, bool lo_open,
                  const std::string& unit) {
        const std::string accepted = rangeText(lo, hi, lo_open, unit);
        const toml::node* n = get(key);
        if (activeKeyRecorder()) record(key, "number", fallback ? fmt::format("{}", *fallback) : "required", accepted, unit, true, n);
        if (!n) {
            if (!fallback) fail(nullptr, key, "missing; accepted: " + accepted);
            return *fallback;
        }
        const double v = number(*n, key, accepted);
        if (v < lo || v > hi || (lo_open && v == lo))
            fail(n, key, fmt::format("value {} is out of range; accepted: {}", v, accepted));
        return v;
    }

    int integer(const std::string& key, int fallback, int lo, int hi) {
        const toml::node* n = get(key);
        if (activeKeyRecorder())
            record(key, "integer", fmt::format("{}", fallback), fmt::format("an integer from {} to {}", lo, hi), "", true, n);
        if (!n) return fallback;
        const std::string accepted = fmt::format("an integer from {} to {}", lo, hi);
        if (!n->is_integer()) fail(n, key, "expected an integer, got " + tomlTypeName(*n) + "; accepted: " + accepted);
        const auto v = *n->value<int64_t>();
        if (v < lo || v > hi) fail(n, key, fmt::format("value {} is out of range; accepted: {}", v, accepted));
        return static_cast<int>(v);
    }

    bool boolean(const std::string& key, bool fallback) {
        const toml::node* n = get(key);
        if (activeKeyRecorder()) record(key, "boolean", fallback ? "true" : "false", "true or false", "", true, n);
        if (!n) return fallback;
        if (!n->is_boolean()) fail(n, key, "expected true or false, got " + tomlTypeName(*n));
        return *n->value<bool>();
    }

    std::string string(const std::string& key, std::optional<std::string> fallback,
                       const std::vector<std::string>& allowed = {}) {
        std::string accepted = "a string";
        if (!allowed.empty()) {
            accepted = "one of";
            for (const auto& a : allowed) accepted += " \"" + a + "\"";
        }
        const toml::node* n = get(key);
        if (activeKeyRecorder()) {
            const auto value = n ? n->value<std::string>() : fallback;
            record(key, "string", fallback ? "\"" + *fallback + "\"" : "required", accepted, "", true, n, value.value_or(""));
        }
        if (!n) {
            if (!fallback) fail(nullptr, key, "missing; accepted: " + accepted);
            return *fallback;
        }
        if (!n->is_string()) fail(n, key, "expected a string, got " + tomlTypeName(*n) + "; accepted: " + accepted);
        std::string v = *n->value<std::string>();
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
            fail(n, key, "\"" + v + "\" is not accepted; accepted: " + accepted);
        return v;
    }

    std::vector<double> numbers(const toml::node& n, const std::string& key, std::size_t count,
                                const std::string& accepted) const {
        if (activeKeyRecorder()) {
            const toml::node* value = table_.get(key);
            if (value == &n) record(key, "array", "", fmt::format("{} numbers: {}", count, accepted), "", false, &n);
            else if (value && value->is_array())
                record(key, "array", "", fmt::format("rows of {} numbers: {}", count, accepted), "", false, value);
        }
        const toml::array* a = n.as_array();
        if (!a || a->size() != count)
            fail(&n, key, fmt::format("expected an array of {} numbers; accepted: {}", count, accepted));
        std::vector<double> out;
        for (const auto& item : *a) out.push_back(number(item, key, accepted));
        return out;
    }

    Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback, const std::string& unit,
                            bool nonzero = false) {
        const toml::node* n = get(key);
        const std::string accepted = "[x, y, z]" + (unit.empty() ? "" : " in " + unit) + (nonzero ? ", not all zero" : "");
        if (activeKeyRecorder())
            record(key, "array", fmt::format("[{}, {}, {}]", fallback.x(), fallback.y(), fallback.z()), accepted, unit, true, n);
        if (!n) return fallback;
        const auto v = numbers(*n, key, 3, accepted);
        Eigen::Vector3d out(v[0], v[1], v[2]);
        if (nonzero && out.norm() == 0.0) fail(n, key, "must not be the zero vector; accepted: " + accepted);
        return out;
    }

    const toml::table* subtable(const std::string& key) {
        const toml::node* n = get(key);
        if (activeKeyRecorder()) record(key, "table", "", "a table [" + qualified(key) + "]", "", true, n);
        if (!n) return nullptr;
        if (!n->is_table()) fail(n, key, "expected a table [" + qualified(key) + "], got " + tomlTypeName(*n));
        return n->as_table();
    }

    void finish() const {
        for (auto&& [k, v] : table_) {
            const std::string name(k.str());
            if (!seen_.count(name)) {
                std::string known;
                for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
                throw InputError(fmt::format("{}:{}: key '{}': unknown key; accepted here: {}", file_,
                                             k.source().begin.line, qualified(name), known));
            }
        }
    }

private:
    static std::string tomlKind(const toml::node& n) {
        return n.is_table() ? "table" : n.is_array() ? "array" : n.is_string() ? "string" : n.is_boolean() ? "boolean"
               : n.is_integer() ? "integer" : n.is_floating_point() ? "number" : "";
    }
    void record(const std::string& key, const std::string& type, const std::string& fallback, const std::string& accepted,
                const std::string& unit, bool typed, const toml::node* n, const std::string& value = "") const {
        KeyUse use;
        use.table = prefix_;
        use.key = key;
        use.type = type.empty() && n ? tomlKind(*n) : type;
        use.fallback = fallback;
        use.accepted = accepted;
        use.unit = unit;
        use.value = value;
        use.typed = typed;
        use.node = n;
        activeKeyRecorder()->use(use);
    }

    static std::string rangeText(double lo, double hi, bool lo_open, const std::string& unit) {
        std::string s = "a number";
        if (std::isfinite(lo) && std::isfinite(hi)) s += fmt::format(" {} {} and <= {}", lo_open ? ">" : ">=", lo, hi);
        else if (std::isfinite(lo)) s += fmt::format(" {} {}", lo_open ? ">" : ">=", lo);
        else if (std::isfinite(hi)) s += fmt::format(" <= {}", hi);
        return unit.empty() ? s : s + " (" + unit + ")";
    }

    const toml::table& table_;
    std::string prefix_;
    std::string file_;
    std::set<std::string> seen_;
};


// An array of numbers of any length (at least `min_size`), each within [lo, hi].
inline std::vector<double> numberArray(TableReader& r, const std::string& key, std::size_t min_size, double lo, double hi,
                                const std::string& unit, bool required) {
    const toml::node* n = r.get(key);
    const std::string accepted = fmt::format("an array of numbers{}{}", std::isfinite(lo) || std::isfinite(hi)
                                                                            ? fmt::format(" in [{}, {}]", lo, hi) : "",
                                             unit.empty() ? "" : " (" + unit + ")");
    if (!n) {
        if (required) r.fail(nullptr, key, "missing; accepted: " + accepted);
        return {};
    }
    const toml::array* a = n->as_array();
    if (!a) r.fail(n, key, "expected " + accepted + ", got " + tomlTypeName(*n));
    if (a->size() < min_size) r.fail(n, key, fmt::format("expected at least {} values; accepted: {}", min_size, accepted));
    std::vector<double> out;
    for (const auto& item : *a) {
        const double v = r.number(item, key, accepted);
        if (v < lo || v > hi) r.fail(&item, key, fmt::format("value {} is out of range; accepted: {}", v, accepted));
        out.push_back(v);
    }
    return out;
}


}  // namespace rotor3d
