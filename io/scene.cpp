#include "io/scene.hpp"

#include "io/input_file.hpp"
#include "io/scene_table.hpp"
#include "model/body_force.hpp"

#include <toml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace pfsph::io {

namespace {

using detail::fail;
using detail::Table;
using detail::type_name;
using Value = toml::value;

const Value* section(const Value& root, const std::string& name, const std::string& file) {
  const auto& t = root.as_table();
  auto it = t.find(name);
  if (it == t.end()) return nullptr;
  if (!it->second.is_table())
    fail(file, name, std::string("expected a table [") + name + "], got " + type_name(it->second), &it->second);
  return &it->second;
}

// ---------------------------------------------------------------------------------------------
/// Where `s` stops being valid UTF-8 ("line L, column C: ..."), or "" when it is valid. TOML text
/// must be UTF-8; checked before toml11 sees it, because toml11 3.7.1 reads past its buffer when it
/// reports an invalid sequence inside a literal string (found by fuzz/; the input is kept as
/// fuzz/crashers/scene/crash-f15cc3f6...).
std::string utf8_problem(const std::string& s) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0, min = 0;
    if (c < 0x80) {
      len = 1;
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07, min = 0x10000;
    }
    bool ok = len > 0 && i + len <= s.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      ok = (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3F);
    }
    ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok) {
      std::ostringstream m;
      m << "line " << line << ", column " << col << ": byte 0x" << std::hex << static_cast<int>(c)
        << " does not start a valid UTF-8 sequence (a scene file must be UTF-8 text)";
      return m.str();
    }
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
  return {};
}

/// Where arrays and inline tables of `s` nest deeper than kMaxTomlNesting ("line L, column C: ..."), or "".
/// toml11 3.7.1 parses them by recursion, and a few thousand '[' or '{' overflow the stack (a segfault,
/// found by hand in issue 33: 100,000 '[' after a key); so they are counted first, outside strings and
/// comments.
std::string nesting_problem(const std::string& s) {
  std::size_t line = 1, col = 1, depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i, ++col) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      col = 0;
    } else if (c == '#') {  // a comment: to the end of the line
      while (i + 1 < s.size() && s[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {  // a string, basic or literal, on one line or on several
      const std::size_t q = s.compare(i, 3, std::string(3, c)) == 0 ? 3 : 1;
      std::size_t j = i + q;
      for (; j < s.size(); ++j) {
        if (c == '"' && s[j] == '\\') {  // an escape: the next character is the string's
          ++j;
          continue;
        }
        if (s[j] == '\n' && q == 1) break;  // unterminated on its line: toml11 refuses it
        if (s[j] == '\n') ++line;
        if (s.compare(j, q, std::string(q, c)) == 0) break;
      }
      i = j < s.size() && s[j] == '\n' ? j - 1 : j + q - 1;  // a newline is the loop's
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxTomlNesting) {
        std::ostringstream m;
        m << "line " << line << ", column " << col << ": arrays and inline tables nested deeper than "
          << kMaxTomlNesting << " levels (a scene or sweep file needs at most 3)";
        return m.str();
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

// --set overrides: "a.b.c=value". The value is read as TOML (numbers, booleans, arrays, quoted
// strings); anything that does not parse as TOML is taken as a plain string. Either way the value is
// parsed from a source named "--set a.b.c=value", so an error at it names the --set argument
// (detail::fail), and its numbers are checked against their type's range like the file's.

void apply_override(Value& root, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set " + spec + ": expected key=value (for example physics.viscosity=0.03)");
  const std::string path = spec.substr(0, eq), text = spec.substr(eq + 1);
  if (const auto bad = toml_text_problem(spec); !bad.empty()) throw SceneError("--set " + path + ": " + bad);
  const std::string source = std::string(detail::set_source_prefix) + spec;
  auto parse_value = [&](const std::string& toml_text) {
    std::istringstream in("v = " + toml_text);
    return toml::parse(in, source).as_table().at("v");
  };
  Value parsed;
  try {
    parsed = parse_value(text);
  } catch (const std::exception&) {
    try {
      parsed = parse_value(toml_string(text));  // a plain string, with its source
    } catch (const std::exception&) {
      parsed = Value(text);
    }
  }
  detail::check_number_literals(parsed, source, path);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  Value* cur = &root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    if (cur->is_array()) {
      char* end = nullptr;
      const long idx = std::strtol(parts[i].c_str(), &end, 10);
      if (*end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= cur->as_array().size())
        throw SceneError("--set " + spec + ": '" + parts[i] + "' is not an index of the " +
                         std::to_string(cur->as_array().size()) + " entries of '" + parts[i - 1] + "'");
      cur = &cur->as_array()[static_cast<std::size_t>(idx)];
      if (last) *cur = parsed;
      continue;
    }
    if (!cur->is_table()) throw SceneError("--set " + spec + ": '" + parts[i - 1] + "' is not a table");
    auto& t = cur->as_table();
    if (last) {
      t[parts[i]] = parsed;
    } else {
      if (!t.count(parts[i])) t[parts[i]] = toml::table{};
      cur = &t[parts[i]];
    }
  }
}

// ---------------------------------------------------------------------------------------------

/// An entry of an array of tables (E: Schedule or GeneratorSpec) keyed by the rows of `sections`,
/// through their EntryKey `m` (KeyRow::schedule or KeyRow::generator).
template <class E>
using EntryMember = detail::EntryKey<E> detail::KeyRow::*;

template <class E>
int last_stage(EntryMember<E> m) {
  int last = -1;
  for (const auto& r : detail::key_rows()) last = std::max(last, (r.*m).stage);
  return last;
}

/// Calls f(row) for the rows of `sections` keying the entry `e` at `stage`.
template <class E, class F>
void for_entry_keys(const std::vector<std::string>& sections, EntryMember<E> m, const E& e, int stage, F&& f) {
  for (const auto& r : detail::key_rows()) {
    const auto& x = r.*m;
    if (x.stage == stage && std::find(sections.begin(), sections.end(), r.doc.section) != sections.end() &&
        (!x.applies || x.applies(e)))
      f(r, x);
  }
}

/// Reads the stages first..last of an entry: each stage's keys, then their checks.
template <class E>
void read_entry(const Table& t, const Scene& s, E& e, const std::vector<std::string>& sections, EntryMember<E> m,
                int first, int last) {
  for (int stage = first; stage <= last; ++stage) {
    for_entry_keys(sections, m, e, stage, [&](const auto&, const auto& x) {
      if (x.read) x.read(t, s, e);
    });
    for_entry_keys(sections, m, e, stage, [&](const auto&, const auto& x) {
      if (x.check) x.check(t, e);
    });
  }
}

/// Refuses the keys that belong to other entries than `e` (a ramp's every/by/limit, a steps' end/to).
template <class E>
void refuse_others_keys(const Table& t, const E& e, const std::vector<std::string>& sections, EntryMember<E> m) {
  std::string names, first, when;
  bool present = false;
  for (const auto& r : detail::key_rows()) {
    const auto& x = r.*m;
    if (x.stage < 0 || !x.applies || x.applies(e) ||
        std::find(sections.begin(), sections.end(), r.doc.section) == sections.end())
      continue;
    names += (names.empty() ? "" : "/") + r.doc.key;
    if (first.empty()) first = r.doc.key, when = x.applies_when;
    present = present || t.has(r.doc.key);
  }
  if (present) t.error(first, names + " belong to " + when);
}

template <class E>
void write_entry(std::ostream& o, const E& e, const std::vector<std::string>& sections, EntryMember<E> m) {
  for (int stage = 0; stage <= last_stage(m); ++stage)
    for_entry_keys(sections, m, e, stage, [&](const auto&, const auto& x) {
      if (x.write) x.write(o, e);
    });
}

const std::vector<std::string> schedule_sections = {"schedule"};
std::vector<std::string> generator_sections(const GeneratorSpec& g) { return {"particles", "particles." + g.type}; }

GeneratorSpec read_generator(const Table& t, const Scene& s) {
  GeneratorSpec g;
  read_entry(t, s, g, {"particles"}, &detail::KeyRow::generator, 0, 0);  // the type: it names the other sections
  t.check_keys(generator_sections(g));
  if (g.type == "plate") g.kind = Kind::solid;  // a plate is solid: its kind is not a key
  read_entry(t, s, g, generator_sections(g), &detail::KeyRow::generator, 1, last_stage(&detail::KeyRow::generator));
  return g;
}

Schedule read_schedule(const Table& t, const Scene& s) {
  t.check_keys(schedule_sections);
  Schedule sc;
  read_entry(t, s, sc, schedule_sections, &detail::KeyRow::schedule, 0, last_stage(&detail::KeyRow::schedule));
  refuse_others_keys(t, sc, schedule_sections, &detail::KeyRow::schedule);
  return sc;
}

/// The plain sections in table order, and every top-level section (plain, then arrays of tables).
std::vector<std::string> plain_sections() {
  std::vector<std::string> out;
  for (const auto& r : detail::key_rows())
    if (!detail::is_array_section(r.doc.section) && std::find(out.begin(), out.end(), r.doc.section) == out.end())
      out.push_back(r.doc.section);
  return out;
}
std::vector<std::string> top_sections() {
  std::vector<std::string> out = plain_sections();
  for (const auto& r : detail::key_rows()) {
    const std::string top = r.doc.section.substr(0, r.doc.section.find('.'));
    if (std::find(out.begin(), out.end(), top) == out.end()) out.push_back(top);
  }
  return out;
}

/// What a plain section must hold when it is absent, or nullptr when it may be left out.
const char* missing_section(const std::string& name) {
  if (name == "domain") return "section [domain] is required (lo, hi, periodic)";
  if (name == "physics") return "section [physics] is required (at least `effects`)";
  if (name == "run") return "section [run] is required (steps or end_time)";
  return nullptr;
}

/// Checks across the keys of a plain section, after its rows are read.
void finish_section(const std::string& name, const Table& t, Scene& s, const Value* v) {
  auto& rc = s.run;
  auto& P = rc.params;
  const std::string& file = t.file();
  if (name == "domain") {
    try {
      rc.box.validate(P.h);
    } catch (const std::invalid_argument& e) {
      fail(file, "domain", e.what(), v);
    }
  } else if (name == "physics") {
    if (t.has("contact_angle") && P.wall_pressure != pfsph::model::WallPressure::summed)
      s.warnings.push_back(std::string("the contact-angle calibration was measured with wall_pressure = summed; this "
                                       "scene has ") +
                           pfsph::model::to_string(P.wall_pressure));
    if (const auto need = pfsph::model::effect_needs_problem(rc.effects, P.mu); !need.why.empty())
      t.error(need.missing_effect ? "effects" : "viscosity", need.why);
    if (rc.effects.viscosity() && P.mu == 0.0) s.warnings.push_back("viscosity is enabled with viscosity = 0");
    if (const std::string why = pfsph::model::kolmogorov_box_problem(rc.effects, rc.box); !why.empty())
      t.error("effects", why);
  } else if (name == "eos") {
    if (P.eos.kind == pfsph::model::EosKind::linear)
      for (const char* k : {"kT", "a", "b", "rho_s"})
        if (t.has(k)) t.error(k, "belongs to kind = \"van_der_waals\"");
    try {
      pfsph::model::Eos check(P.eos);
    } catch (const std::invalid_argument& e) {
      fail(file, "eos", e.what());
    }
  }
}

/// Warnings for parameters set without the effect they act through (the key table's KeyRow::effect): the
/// [physics] keys given in the file or by --set (not defaulted), one warning per effect naming its keys, and
/// the schedules of such a parameter.
void effect_warnings(const Table& physics, Scene& s) {
  const auto& effects = s.run.effects;
  for (const auto e : model::all_effects) {
    if (effects.has(e)) continue;
    std::vector<std::string> keys;
    for (const auto& r : detail::key_rows())
      if (r.doc.section == "physics" && r.effect == e && physics.has(r.doc.key)) keys.push_back(physics.key(r.doc.key));
    for (std::size_t i = 0; i < s.run.schedules.size(); ++i)
      if (detail::scheduled_row(s.run.schedules[i].param).effect == e)
        keys.push_back("schedule." + std::to_string(i) + " (parameter " + to_string(s.run.schedules[i].param) + ")");
    if (keys.empty()) continue;
    std::string list;
    for (std::size_t i = 0; i < keys.size(); ++i)
      list += (i == 0 ? "" : i + 1 == keys.size() ? " and " : ", ") + keys[i];
    s.warnings.push_back(list + (keys.size() == 1 ? " is" : " are") + " set but the effect '" + model::to_string(e) +
                         "' is not enabled (physics.effects): " + (keys.size() == 1 ? "it has" : "they have") +
                         " no effect");
  }
}

Scene parse_root(Value& root, const std::string& file, const std::filesystem::path& base_dir) {
  const std::vector<std::string> sections = top_sections();
  for (const auto& [k, v] : root.as_table())
    if (std::find(sections.begin(), sections.end(), k) == sections.end()) {
      std::string list;
      for (const auto& n : sections) list += (list.empty() ? "" : ", ") + n;
      fail(file, k, "unknown section (expected " + list + ")", &v);
    }

  Scene s;
  s.file = file;
  RunConfig& rc = s.run;
  static const Value empty = toml::table{};
  const Value* physics = &empty;
  for (const auto& name : plain_sections()) {
    const Value* v = section(root, name, file);
    if (!v)
      if (const char* why = missing_section(name)) fail(file, name, why);
    const Table t(v ? *v : empty, file, name);
    t.check_keys({name});
    for (const auto& r : detail::key_rows())
      if (r.doc.section == name && r.read) r.read(t, s);
    finish_section(name, t, s, v);
    if (name == "physics" && v) physics = v;
  }

  auto array_of_tables = [&](const char* name) -> std::vector<const Value*> {
    std::vector<const Value*> out;
    const auto& tab = root.as_table();
    auto it = tab.find(name);
    if (it == tab.end()) return out;
    if (!it->second.is_array())
      fail(file, name, std::string("expected an array of tables [[") + name + "]]", &it->second);
    for (const auto& e : it->second.as_array()) {
      if (!e.is_table()) fail(file, name, std::string("expected an array of tables [[") + name + "]]", &e);
      out.push_back(&e);
    }
    return out;
  };

  std::size_t k = 0;
  for (const Value* v : array_of_tables("schedule")) {
    const Table t(*v, file, "schedule." + std::to_string(k++));
    rc.schedules.push_back(read_schedule(t, s));
  }
  k = 0;
  for (const Value* v : array_of_tables("particles")) {
    const Table t(*v, file, "particles." + std::to_string(k++));
    GeneratorSpec g = read_generator(t, s);
    if (g.type == "csv") g.file = (base_dir / g.file).string();
    s.generators.push_back(g);
  }
  if (s.generators.empty()) fail(file, "particles", "a scene needs at least one [[particles]] generator");
  effect_warnings(Table(*physics, file, "physics"), s);
  return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                  const std::filesystem::path& base_dir) {
  Value root;
  if (const auto bad = toml_text_problem(text); !bad.empty()) throw SceneError(name + ": not valid TOML: " + bad);
  try {
    std::istringstream in(text);
    root = toml::parse(in, name);
  } catch (const toml::exception& e) {  // syntax_error, and the internal_error toml11 throws on some input
    throw SceneError(name + ": not valid TOML:\n" + e.what());
  }
  try {
    detail::check_number_literals(root, name, "");
  } catch (const toml::exception& e) {
    throw SceneError(name + ": " + e.what());
  }
  for (const auto& o : overrides) apply_override(root, o);
  try {
    return parse_root(root, name, base_dir);
  } catch (const toml::exception& e) {
    throw SceneError(name + ": " + e.what());
  }
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = read_input_file(file, {"scene file", kMaxTextBytes, ""});
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
  return parse_scene(text, file.string(), overrides, file.parent_path());
}

std::string toml_text_problem(const std::string& text) {
  if (auto bad = utf8_problem(text); !bad.empty()) return bad;
  return nesting_problem(text);
}

// ---------------------------------------------------------------------------------------------

std::string resolved_toml(const Scene& s) {
  const auto& rc = s.run;
  std::ostringstream o;
  o << std::setprecision(17);
  o << "# resolved scene: every value as used by the run\n";
  bool first = true;
  for (const auto& name : plain_sections()) {
    o << (first ? "" : "\n") << "[" << name << "]\n";
    first = false;
    for (const auto& r : detail::key_rows())
      if (r.doc.section == name && r.write) r.write(o, s);
  }
  for (const auto& sc : rc.schedules) {
    o << "\n[[schedule]]\n";
    write_entry(o, sc, schedule_sections, &detail::KeyRow::schedule);
  }
  for (const auto& g : s.generators) {
    o << "\n[[particles]]\n";
    write_entry(o, g, generator_sections(g), &detail::KeyRow::generator);
  }
  return o.str();
}

}  // namespace pfsph::io
