#include "io/scene.hpp"

#include "io/scene_table.hpp"

#include <toml.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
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

// --set overrides: "a.b.c=value". The value is read as TOML (numbers, booleans, arrays, quoted
// strings); anything that does not parse as TOML is taken as a plain string.

void apply_override(Value& root, const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set " + spec + ": expected key=value (for example physics.viscosity=0.03)");
  const std::string path = spec.substr(0, eq), text = spec.substr(eq + 1);
  if (const auto bad = utf8_problem(spec); !bad.empty()) throw SceneError("--set " + path + ": " + bad);
  Value parsed;
  try {
    std::istringstream in("v = " + text);
    parsed = toml::parse(in, "--set").as_table().at("v");
  } catch (const std::exception&) {
    parsed = Value(text);
  }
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

Lattice parse_lattice(const std::string& s) {
  if (s == "fcc") return Lattice::fcc;
  if (s == "sc") return Lattice::sc;
  throw std::invalid_argument("unknown lattice '" + s + "' (expected 'fcc' or 'sc')");
}
const char* to_string(Lattice l) { return l == Lattice::fcc ? "fcc" : "sc"; }

Kind parse_kind(const std::string& s) {
  if (s == "fluid") return Kind::fluid;
  if (s == "solid") return Kind::solid;
  throw std::invalid_argument("unknown particle kind '" + s + "' (expected 'fluid' or 'solid')");
}

GeneratorSpec read_generator(const Table& t, const Scene& s) {
  GeneratorSpec g;
  g.type = t.required_string("type");
  static const std::set<std::string> types = {"block", "drop", "plate", "film", "csv"};
  if (!types.count(g.type))
    t.error("type", "unknown generator type '" + g.type + "' (expected block, drop, plate, film or csv)");
  t.check_keys({"particles", "particles." + g.type});
  const auto& P = s.run.params;
  const auto& box = s.run.box;
  if (g.type != "csv") {
    g.lattice = t.parse_enum("lattice", "fcc", parse_lattice);
    g.spacing = t.number("spacing", default_spacing(g.lattice, P.n0, P.mass));
    if (!(g.spacing > 0.0)) t.error("spacing", "must be > 0");
  }
  if (g.type == "block") {
    g.kind = t.parse_enum("kind", "fluid", parse_kind);
    g.lo = t.required_vec3("lo");
    g.hi = t.required_vec3("hi");
    for (int d = 0; d < 3; ++d)
      if (!(g.hi[d] > g.lo[d])) t.error("hi", "must exceed lo on every axis");
    g.velocity = t.vec3("velocity", Vec3::Zero());
  } else if (g.type == "drop") {
    g.centre = t.required_vec3("centre");
    g.radius = t.required_number("radius");
    if (!(g.radius > 0.0)) t.error("radius", "must be > 0");
    g.velocity = t.vec3("velocity", Vec3::Zero());
  } else if (g.type == "plate" || g.type == "film") {
    g.kind = g.type == "plate" ? Kind::solid : Kind::fluid;
    g.surface = t.required_number("surface");
    g.lo = Vec3(box.lo[0], box.lo[1], 0.0);
    g.hi = Vec3(box.hi[0], box.hi[1], 0.0);
    if (t.has("lo")) {
      const auto v = t.numbers("lo", 2);
      g.lo = Vec3(v[0], v[1], 0.0);
    }
    if (t.has("hi")) {
      const auto v = t.numbers("hi", 2);
      g.hi = Vec3(v[0], v[1], 0.0);
    }
    for (int d = 0; d < 2; ++d)
      if (!(g.hi[d] > g.lo[d])) t.error("hi", "must exceed lo in x and y");
    if (g.type == "plate") {
      g.side = t.string("side", "below");
      if (g.side != "below" && g.side != "above") t.error("side", "expected 'below' or 'above', got '" + g.side + "'");
      const double d = layer_spacing(g.lattice, g.spacing);
      const auto auto_layers = std::max<std::int64_t>(4, static_cast<std::int64_t>(std::ceil(P.h / d - 1e-9)));
      const auto layers = t.integer("layers", auto_layers);
      if (layers > 1000000) t.error("layers", "at most 10^6 layers, got " + std::to_string(layers));
      if (layers < 4 || layers * d < P.h - 1e-9)
        t.error("layers", "a wall needs at least 4 layers and a thickness of at least h (model.md §8): " +
                              std::to_string(layers) + " layers of " + std::to_string(d) + " h");
      g.layers = static_cast<int>(layers);
      g.velocity = t.vec3("velocity", Vec3::Zero());
    } else {
      g.thickness = t.required_number("thickness");
      if (!(g.thickness > 0.0)) t.error("thickness", "must be > 0");
    }
  } else {  // csv
    g.file = t.required_string("file");
    g.kind = t.parse_enum("kind", "fluid", parse_kind);
  }
  return g;
}

Schedule read_schedule(const Table& t) {
  t.check_keys({"schedule"});
  Schedule s;
  t.required_string("parameter");
  s.param = t.parse_enum("parameter", "", parse_scheduled_param);
  const std::string kind = t.string("kind", "ramp");
  if (kind == "ramp")
    s.kind = Schedule::Kind::ramp;
  else if (kind == "steps")
    s.kind = Schedule::Kind::steps;
  else
    t.error("kind", "expected 'ramp' or 'steps', got '" + kind + "'");
  const std::string clock = t.string("clock", "step");
  if (clock == "step")
    s.clock = Schedule::Clock::step;
  else if (clock == "time")
    s.clock = Schedule::Clock::time;
  else
    t.error("clock", "expected 'step' or 'time', got '" + clock + "'");
  s.start = t.number("start", 0.0);
  if (s.start < 0.0) t.error("start", "must be >= 0");
  return s;
}

double base_value(const pfsph::model::ModelParams& p, ScheduledParam q) {
  switch (q) {
    case ScheduledParam::alpha:
      return p.alpha_deg;
    case ScheduledParam::g:
      return p.g;
    case ScheduledParam::s_sf:
      return p.s_sf;
    case ScheduledParam::kT:
      return p.kT;
  }
  return 0.0;
}

void finish_schedule(const Table& t, Schedule& s, const pfsph::model::ModelParams& p) {
  s.from = t.number("from", base_value(p, s.param));
  if (s.kind == Schedule::Kind::ramp) {
    s.end = t.required_number("end");
    s.to = t.required_number("to");
    if (!(s.end > s.start)) t.error("end", "must be later than start");
    if (t.has("every") || t.has("by") || t.has("limit")) t.error("every", "every/by/limit belong to kind = \"steps\"");
  } else {
    s.every = t.required_number("every");
    s.by = t.required_number("by");
    s.limit = t.opt_number("limit");
    if (!(s.every > 0.0)) t.error("every", "must be > 0");
    if (t.has("end") || t.has("to")) t.error("end", "end/to belong to kind = \"ramp\"");
  }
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
  auto& P = rc.params;
  static const Value empty = toml::table{};
  for (const auto& name : plain_sections()) {
    const Value* v = section(root, name, file);
    if (!v)
      if (const char* why = missing_section(name)) fail(file, name, why);
    const Table t(v ? *v : empty, file, name);
    t.check_keys({name});
    for (const auto& r : detail::key_rows())
      if (r.doc.section == name && r.read) r.read(t, s);
    finish_section(name, t, s, v);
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
    Schedule sc = read_schedule(t);
    finish_schedule(t, sc, P);
    rc.schedules.push_back(sc);
  }
  k = 0;
  for (const Value* v : array_of_tables("particles")) {
    const Table t(*v, file, "particles." + std::to_string(k++));
    GeneratorSpec g = read_generator(t, s);
    if (g.type == "csv") g.file = (base_dir / g.file).string();
    s.generators.push_back(g);
  }
  if (s.generators.empty()) fail(file, "particles", "a scene needs at least one [[particles]] generator");
  return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                  const std::filesystem::path& base_dir) {
  Value root;
  if (const auto bad = utf8_problem(text); !bad.empty()) throw SceneError(name + ": not valid TOML: " + bad);
  try {
    std::istringstream in(text);
    root = toml::parse(in, name);
  } catch (const toml::exception& e) {  // syntax_error, and the internal_error toml11 throws on some input
    throw SceneError(name + ": not valid TOML:\n" + e.what());
  }
  for (const auto& o : overrides) apply_override(root, o);
  try {
    return parse_root(root, name, base_dir);
  } catch (const toml::exception& e) {
    throw SceneError(name + ": " + e.what());
  }
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file.string(), overrides, file.parent_path());
}

// ---------------------------------------------------------------------------------------------

std::string resolved_toml(const Scene& s) {
  const auto& rc = s.run;
  std::ostringstream o;
  o << std::setprecision(17);
  auto v3 = [](const Vec3& v) { return detail::toml_vec3(v); };
  auto q = [](const std::string& x) { return detail::toml_string(x); };
  o << "# resolved scene: every value as used by the run\n";
  bool first = true;
  for (const auto& name : plain_sections()) {
    o << (first ? "" : "\n") << "[" << name << "]\n";
    first = false;
    for (const auto& r : detail::key_rows())
      if (r.doc.section == name && r.write) r.write(o, s);
  }
  for (const auto& sc : rc.schedules) {
    o << "\n[[schedule]]\nparameter = " << q(to_string(sc.param))
      << "\nkind = " << q(sc.kind == Schedule::Kind::ramp ? "ramp" : "steps")
      << "\nclock = " << q(sc.clock == Schedule::Clock::step ? "step" : "time") << "\nstart = " << sc.start
      << "\nfrom = " << sc.from << "\n";
    if (sc.kind == Schedule::Kind::ramp)
      o << "end = " << sc.end << "\nto = " << sc.to << "\n";
    else {
      o << "every = " << sc.every << "\nby = " << sc.by << "\n";
      if (sc.limit) o << "limit = " << *sc.limit << "\n";
    }
  }
  for (const auto& g : s.generators) {
    o << "\n[[particles]]\ntype = " << q(g.type) << "\n";
    if (g.type != "csv") o << "lattice = " << q(to_string(g.lattice)) << "\nspacing = " << g.spacing << "\n";
    if (g.type == "block")
      o << "kind = " << q(g.kind == Kind::fluid ? "fluid" : "solid") << "\nlo = " << v3(g.lo) << "\nhi = " << v3(g.hi)
        << "\nvelocity = " << v3(g.velocity) << "\n";
    if (g.type == "drop")
      o << "centre = " << v3(g.centre) << "\nradius = " << g.radius << "\nvelocity = " << v3(g.velocity) << "\n";
    if (g.type == "plate" || g.type == "film")
      o << "surface = " << g.surface << "\nlo = [" << g.lo[0] << ", " << g.lo[1] << "]\nhi = [" << g.hi[0] << ", "
        << g.hi[1] << "]\n";
    if (g.type == "plate")
      o << "side = " << q(g.side) << "\nlayers = " << g.layers << "\nvelocity = " << v3(g.velocity) << "\n";
    if (g.type == "film") o << "thickness = " << g.thickness << "\n";
    if (g.type == "csv")
      o << "file = " << q(g.file) << "\nkind = " << q(g.kind == Kind::fluid ? "fluid" : "solid") << "\n";
  }
  return o.str();
}

}  // namespace pfsph::io
