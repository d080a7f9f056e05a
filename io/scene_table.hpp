// The scene parser's internals shared by io/scene.cpp (the driver) and io/scene_keys.cpp (the key
// table): a TOML table read key by key with errors naming the file, the key, the line and what was
// expected, and the key table's rows with their bindings. Private to io/.
#pragma once
#include <toml.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/scene.hpp"

namespace pfsph::io::detail {

using Value = toml::value;

// ---------------------------------------------------------------------------------------------
// Errors that name the file, the key and what was expected; with the line when toml11 knows it.

inline std::string where_line(const Value* v) {
  if (!v) return "";
  const auto loc = v->location();
  if (loc.line() == 0) return "";
  return " (line " + std::to_string(loc.line()) + ": `" + loc.line_str() + "`)";
}

[[noreturn]] inline void fail(const std::string& file, const std::string& key, const std::string& msg,
                              const Value* v = nullptr) {
  throw SceneError(file + ": " + key + ": " + msg + where_line(v));
}

inline const char* type_name(const Value& v) {
  switch (v.type()) {
    case toml::value_t::boolean:
      return "a boolean";
    case toml::value_t::integer:
      return "an integer";
    case toml::value_t::floating:
      return "a number";
    case toml::value_t::string:
      return "a string";
    case toml::value_t::array:
      return "an array";
    case toml::value_t::table:
      return "a table";
    default:
      return "a date or time";
  }
}

/// One table of the scene, read key by key; check_keys() rejects keys the key table does not list.
class Table {
 public:
  Table(const Value& v, std::string file, std::string path) : v_(v), file_(std::move(file)), path_(std::move(path)) {}

  bool has(const std::string& k) const { return v_.as_table().count(k) != 0; }
  const Value& at(const std::string& k) const { return v_.as_table().at(k); }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  const std::string& file() const { return file_; }
  const Value& value() const { return v_; }

  void check_keys(const std::vector<std::string>& sections) const {
    for (const auto& [k, val] : v_.as_table()) {
      bool known = false;
      for (const auto& d : scene_keys())
        if (d.key == k && std::find(sections.begin(), sections.end(), d.section) != sections.end()) known = true;
      if (!known) {
        std::string list;
        for (const auto& d : scene_keys())
          if (std::find(sections.begin(), sections.end(), d.section) != sections.end())
            list += (list.empty() ? "" : ", ") + d.key;
        fail(file_, key(k), "unknown key (known keys here: " + list + ")", &val);
      }
    }
  }

  double number(const std::string& k, double def) const { return has(k) ? number_at(k) : def; }
  std::optional<double> opt_number(const std::string& k) const {
    return has(k) ? std::optional<double>(number_at(k)) : std::nullopt;
  }
  double required_number(const std::string& k) const {
    if (!has(k)) fail(file_, key(k), "is required (a number)");
    return number_at(k);
  }
  std::int64_t integer(const std::string& k, std::int64_t def) const {
    if (!has(k)) return def;
    const Value& x = at(k);
    if (!x.is_integer()) fail(file_, key(k), std::string("expected an integer, got ") + type_name(x), &x);
    return x.as_integer();
  }
  std::uint64_t count(const std::string& k, std::uint64_t def) const {
    const auto n = integer(k, static_cast<std::int64_t>(def));
    if (n < 0) fail(file_, key(k), "must be >= 0 (got " + std::to_string(n) + ")", &at(k));
    return static_cast<std::uint64_t>(n);
  }
  bool boolean(const std::string& k, bool def) const {
    if (!has(k)) return def;
    const Value& x = at(k);
    if (!x.is_boolean()) fail(file_, key(k), std::string("expected true or false, got ") + type_name(x), &x);
    return x.as_boolean();
  }
  std::string string(const std::string& k, const std::string& def) const {
    if (!has(k)) return def;
    const Value& x = at(k);
    if (!x.is_string()) fail(file_, key(k), std::string("expected a string, got ") + type_name(x), &x);
    return x.as_string().str;
  }
  std::string required_string(const std::string& k) const {
    if (!has(k)) fail(file_, key(k), "is required (a string)");
    return string(k, "");
  }
  std::vector<double> numbers(const std::string& k, std::size_t n) const {
    const Value& x = at(k);
    if (!x.is_array() || x.as_array().size() != n)
      fail(file_, key(k), "expected an array of " + std::to_string(n) + " numbers", &x);
    std::vector<double> out;
    for (const auto& e : x.as_array()) {
      if (e.is_integer())
        out.push_back(static_cast<double>(e.as_integer()));
      else if (e.is_floating())
        out.push_back(e.as_floating());
      else
        fail(file_, key(k), "expected an array of " + std::to_string(n) + " numbers, found " + type_name(e), &x);
    }
    for (double d : out)
      if (!std::isfinite(d)) fail(file_, key(k), "must be finite", &x);
    return out;
  }
  Vec3 vec3(const std::string& k, const Vec3& def) const {
    if (!has(k)) return def;
    const auto a = numbers(k, 3);
    return Vec3(a[0], a[1], a[2]);
  }
  Vec3 required_vec3(const std::string& k) const {
    if (!has(k)) fail(file_, key(k), "is required (an array of 3 numbers)");
    return vec3(k, Vec3::Zero());
  }
  std::vector<std::string> strings(const std::string& k) const {
    const Value& x = at(k);
    if (!x.is_array()) fail(file_, key(k), "expected an array of strings", &x);
    std::vector<std::string> out;
    for (const auto& e : x.as_array()) {
      if (!e.is_string()) fail(file_, key(k), std::string("expected an array of strings, found ") + type_name(e), &x);
      out.push_back(e.as_string().str);
    }
    return out;
  }
  std::array<bool, 3> bools3(const std::string& k, std::array<bool, 3> def) const {
    if (!has(k)) return def;
    const Value& x = at(k);
    if (!x.is_array() || x.as_array().size() != 3) fail(file_, key(k), "expected an array of 3 booleans", &x);
    std::array<bool, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!x.as_array()[i].is_boolean()) fail(file_, key(k), "expected an array of 3 booleans", &x);
      out[i] = x.as_array()[i].as_boolean();
    }
    return out;
  }

  /// Converts a parse failure of a model enum (std::invalid_argument) into a SceneError at this key.
  template <class F>
  auto parse_enum(const std::string& k, const std::string& def, F&& f) const {
    const std::string s = string(k, def);
    try {
      return f(s);
    } catch (const std::invalid_argument& e) {
      fail(file_, key(k), e.what(), has(k) ? &at(k) : nullptr);
    }
  }

  [[noreturn]] void error(const std::string& k, const std::string& msg) const {
    fail(file_, key(k), msg, has(k) ? &at(k) : nullptr);
  }

 private:
  double number_at(const std::string& k) const {
    const Value& x = at(k);
    double d = 0.0;
    if (x.is_integer())
      d = static_cast<double>(x.as_integer());
    else if (x.is_floating())
      d = x.as_floating();
    else
      fail(file_, key(k), std::string("expected a number, got ") + type_name(x), &x);
    if (!std::isfinite(d)) fail(file_, key(k), "must be finite", &x);
    return d;
  }

  const Value& v_;
  std::string file_, path_;
};

/// How a key of an array-of-tables entry (E: a Schedule or a GeneratorSpec) is read into the entry and
/// written from it. An entry is read and written stage by stage, in table order within a stage (the
/// docs keep table order): a key's default, condition or check may use the keys of earlier stages,
/// and the checks of a stage run once all its keys are read. stage < 0: not a key of such an entry.
template <class E>
struct EntryKey {
  int stage = -1;
  std::function<bool(const E&)> applies;  ///< empty: always; else the key belongs to entries where it holds
  std::string applies_when;               ///< ... and those entries are, for messages ("kind = \"steps\"")
  std::function<void(const Table&, const Scene&, E&)> read;
  std::function<void(const Table&, const E&)> check;
  std::function<void(std::ostream&, const E&)> write;
};

/// One row of the key table (io/scene_keys.cpp): the key's documentation, how it is read into the
/// scene (with its typed default and checks) and how the resolved scene writes it. A plain section's
/// key uses `read` and `write` (`read` empty: read by another row's hook, named in its meaning; `write`
/// empty or writing nothing: not in the resolved scene, or not now); a [[schedule]] key uses
/// `schedule`, a [[particles]] key `generator`.
struct KeyRow {
  KeyDoc doc;
  std::function<void(const Table&, Scene&)> read;
  std::function<void(std::ostream&, const Scene&)> write;
  EntryKey<Schedule> schedule = {};
  EntryKey<GeneratorSpec> generator = {};
};
const std::vector<KeyRow>& key_rows();

/// The sections that are arrays of tables ([[schedule]], [[particles]] and its per-type sections);
/// the others are plain tables read row by row.
inline bool is_array_section(const std::string& section) {
  return section == "schedule" || section.rfind("particles", 0) == 0;
}

/// TOML text of a resolved value.
std::string toml_string(const std::string& x);
std::string toml_vec3(const Vec3& v);

}  // namespace pfsph::io::detail
