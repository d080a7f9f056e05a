#include "io/scene.hpp"

#include "io/calibration.hpp"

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

using Value = toml::value;

// ---------------------------------------------------------------------------------------------
// Errors that name the file, the key and what was expected; with the line when toml11 knows it.

std::string where_line(const Value* v) {
  if (!v) return "";
  const auto loc = v->location();
  if (loc.line() == 0) return "";
  return " (line " + std::to_string(loc.line()) + ": `" + loc.line_str() + "`)";
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& msg,
                       const Value* v = nullptr) {
  throw SceneError(file + ": " + key + ": " + msg + where_line(v));
}

const char* type_name(const Value& v) {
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

Scene parse_root(Value& root, const std::string& file, const std::filesystem::path& base_dir) {
  static const std::set<std::string> sections = {"scene", "domain", "physics", "eos",      "integrator",
                                                 "run",   "settle", "output",  "schedule", "particles"};
  for (const auto& [k, v] : root.as_table())
    if (!sections.count(k))
      fail(file, k,
           "unknown section (expected scene, domain, physics, eos, integrator, run, settle, output, schedule, "
           "particles)",
           &v);

  Scene s;
  s.file = file;
  RunConfig& rc = s.run;
  auto& P = rc.params;

  if (const Value* v = section(root, "scene", file)) {
    const Table t(*v, file, "scene");
    t.check_keys({"scene"});
    s.name = t.string("name", "");
    s.description = t.string("description", "");
    const auto seed = t.integer("seed", 1);
    if (seed < 0) t.error("seed", "must be >= 0");
    rc.seed = static_cast<std::uint64_t>(seed);
  }
  if (s.name.empty()) s.name = std::filesystem::path(file).stem().string();

  const Value* dom = section(root, "domain", file);
  if (!dom) fail(file, "domain", "section [domain] is required (lo, hi, periodic)");
  {
    const Table t(*dom, file, "domain");
    t.check_keys({"domain"});
    rc.box.lo = t.required_vec3("lo");
    rc.box.hi = t.required_vec3("hi");
    rc.box.periodic = t.bools3("periodic", {false, false, false});
  }

  const Value* phys = section(root, "physics", file);
  if (!phys) fail(file, "physics", "section [physics] is required (at least `effects`)");
  {
    const Table t(*phys, file, "physics");
    t.check_keys({"physics"});
    if (!t.has("effects")) fail(file, "physics.effects", "is required: the list of terms to compute", phys);
    try {
      rc.effects = pfsph::model::EffectSet::from_names(t.strings("effects"));
    } catch (const std::invalid_argument& e) {
      t.error("effects", e.what());
    }
    P.kernel_constant = t.parse_enum("kernel", "exact", pfsph::model::parse_kernel_constant);
    P.mass = t.number("mass", 1.0);
    if (!(P.mass > 0.0)) t.error("mass", "must be > 0");
    P.n0 = t.number("n0", 39.2);
    if (!(P.n0 > 0.0)) t.error("n0", "must be > 0");
    P.s_ff = t.number("s_ff", 0.18);
    if (P.s_ff < 0.0) t.error("s_ff", "must be >= 0");
    if (t.has("s_sf") && t.has("s_sf_ratio")) t.error("s_sf_ratio", "give s_sf or s_sf_ratio, not both");
    s.s_sf_ratio = t.opt_number("s_sf_ratio");
    if (t.has("contact_angle")) {  // wettability as a target angle, through the shipped calibration
      if (t.has("s_sf") || t.has("s_sf_ratio"))
        t.error("contact_angle", "give one of s_sf, s_sf_ratio and contact_angle");
      const double th = t.number("contact_angle", 90.0);
      try {
        const auto& cal = angle_calibration();
        const RatioForAngle r = ratio_for_angle(cal, th);
        s.s_sf_ratio = r.ratio;
        std::ostringstream m;
        m << "contact_angle = " << th << " degrees gives s_sf/s_ff = " << r.ratio << " +- " << r.error
          << " from the calibration table (data/contact-angle-calibration.csv: "
          << cal.comment.substr(0, cal.comment.find('\n')) << ")";
        if (std::abs(P.s_ff - 0.18) > 1e-12) m << "; the table's s_ff is 0.18, this scene has " << P.s_ff;
        s.warnings.push_back(m.str());
      } catch (const std::invalid_argument& e) {
        t.error("contact_angle", e.what());
      }
    }
    P.s_sf = s.s_sf_ratio ? *s.s_sf_ratio * P.s_ff : t.number("s_sf", 0.0);
    if (P.s_sf < 0.0) t.error(s.s_sf_ratio ? "s_sf_ratio" : "s_sf", "must be >= 0");
    P.mu = t.number("viscosity", 0.1);
    if (P.mu < 0.0) t.error("viscosity", "must be >= 0 (got " + std::to_string(P.mu) + ")");
    P.g = t.number("gravity", 0.0);
    if (P.g < 0.0) t.error("gravity", "is a magnitude and must be >= 0 (its direction comes from alpha)");
    P.alpha_deg = t.number("alpha", 0.0);
    if (P.alpha_deg < -180.0 || P.alpha_deg > 180.0) t.error("alpha", "must lie in [-180, 180] degrees");
    P.kT = t.number("kT", 0.0);
    if (P.kT < 0.0) t.error("kT", "must be >= 0");
    P.noise = t.parse_enum("noise", "consistent", pfsph::model::parse_noise_variant);
    P.wall_pressure = t.parse_enum("wall_pressure", "mirror", pfsph::model::parse_wall_pressure);
    P.wall_velocity = t.parse_enum("wall_velocity", "wall", pfsph::model::parse_wall_velocity);
    if (t.has("contact_angle") && P.wall_pressure != pfsph::model::WallPressure::summed)
      s.warnings.push_back(std::string("the contact-angle calibration was measured with wall_pressure = summed; this "
                                       "scene has ") +
                           pfsph::model::to_string(P.wall_pressure));
    if (const auto need = pfsph::model::effect_needs_problem(rc.effects, P.mu); !need.why.empty())
      t.error(need.missing_effect ? "effects" : "viscosity", need.why);
    if (rc.effects.viscosity() && P.mu == 0.0) s.warnings.push_back("viscosity is enabled with viscosity = 0");
  }
  try {
    rc.box.validate(P.h);
  } catch (const std::invalid_argument& e) {
    fail(file, "domain", e.what(), dom);
  }

  if (const Value* v = section(root, "eos", file)) {
    const Table t(*v, file, "eos");
    t.check_keys({"eos"});
    P.eos.kind = t.parse_enum("kind", "linear", pfsph::model::parse_eos_kind);
    P.eos.c0_sq = t.number("c0_sq", 1.0);
    if (!(P.eos.c0_sq > 0.0)) t.error("c0_sq", "must be > 0");
    if (auto r = t.opt_number("rho0")) {
      if (!(*r > 0.0)) t.error("rho0", "must be > 0");
      P.eos.rho0 = *r;
      P.rho0_explicit = true;
    }
    P.eos.clamp = t.boolean("clamp", true);
    P.eos.kT = t.number("kT", 1.6);
    P.eos.a = t.number("a", 3.0);
    P.eos.b = t.number("b", 1.0 / 3.0);
    P.eos.rho_s = t.number("rho_s", 0.0);
    if (P.eos.rho_s < 0.0) t.error("rho_s", "must be > 0");
    if (P.eos.kind == pfsph::model::EosKind::linear)
      for (const char* k : {"kT", "a", "b", "rho_s"})
        if (t.has(k)) t.error(k, "belongs to kind = \"van_der_waals\"");
  }
  if (!P.rho0_explicit) P.eos.rho0 = pfsph::model::default_rho0(P, rc.effects);
  try {
    pfsph::model::Eos check(P.eos);
  } catch (const std::invalid_argument& e) {
    fail(file, "eos", e.what());
  }

  if (const Value* v = section(root, "integrator", file)) {
    const Table t(*v, file, "integrator");
    t.check_keys({"integrator"});
    rc.integrator.dt = t.number("dt", 0.04);
    if (!(rc.integrator.dt > 0.0)) t.error("dt", "must be > 0");
    rc.integrator.adaptive = t.boolean("adaptive", false);
    rc.integrator.safety = t.number("safety", 1.0);
    if (!(rc.integrator.safety > 0.0 && rc.integrator.safety <= 1.0)) t.error("safety", "must lie in (0, 1]");
    rc.integrator.lambda = t.number("lambda", 0.5);
    if (rc.integrator.lambda < 0.0 || rc.integrator.lambda > 1.0) t.error("lambda", "must lie in [0, 1]");
    rc.integrator.force = t.boolean("force", false);
  }

  const Value* run = section(root, "run", file);
  if (!run) fail(file, "run", "section [run] is required (steps or end_time)");
  {
    const Table t(*run, file, "run");
    t.check_keys({"run"});
    rc.steps = t.count("steps", 0);
    rc.end_time = t.opt_number("end_time");
    if (t.has("steps") == t.has("end_time")) fail(file, "run", "give exactly one of steps and end_time", run);
    if (rc.end_time && !(*rc.end_time > 0.0)) t.error("end_time", "must be > 0");
    rc.mach_warning = t.number("mach_warning", 0.1);
    rc.mach_limit = t.number("mach_limit", 1.0);
    if (!(rc.mach_warning > 0.0)) t.error("mach_warning", "must be > 0");
    if (!(rc.mach_limit > rc.mach_warning)) t.error("mach_limit", "must exceed mach_warning");
  }

  if (const Value* v = section(root, "settle", file)) {
    const Table t(*v, file, "settle");
    t.check_keys({"settle"});
    rc.settle.steps = t.count("steps", 0);
    rc.settle.damping = t.number("damping", 0.02);
    if (rc.settle.damping < 0.0 || rc.settle.damping >= 1.0) t.error("damping", "must lie in [0, 1)");
  }

  if (const Value* v = section(root, "output", file)) {
    const Table t(*v, file, "output");
    t.check_keys({"output"});
    s.output.every = t.count("every", 0);
    s.output.series_every = t.count("series_every", 1);
    if (s.output.series_every == 0) t.error("series_every", "must be >= 1");
    s.output.vtu = t.boolean("vtu", true);
    s.output.csv_particles = t.boolean("csv_particles", false);
    s.output.checkpoint_every = t.count("checkpoint_every", 0);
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
  const auto& P = rc.params;
  std::ostringstream o;
  o << std::setprecision(17);
  auto v3 = [&](const Vec3& v) {
    std::ostringstream t;
    t << std::setprecision(17) << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
    return t.str();
  };
  auto b = [](bool x) { return x ? "true" : "false"; };
  auto q = [](const std::string& x) {
    std::string r = "\"";
    for (char c : x) {
      if (c == '"' || c == '\\') r += '\\';
      r += c;
    }
    return r + "\"";
  };
  o << "# resolved scene: every value as used by the run\n[scene]\nname = " << q(s.name)
    << "\ndescription = " << q(s.description) << "\nseed = " << rc.seed << "\n\n[domain]\nlo = " << v3(rc.box.lo)
    << "\nhi = " << v3(rc.box.hi) << "\nperiodic = [" << b(rc.box.periodic[0]) << ", " << b(rc.box.periodic[1]) << ", "
    << b(rc.box.periodic[2]) << "]\n\n[physics]\neffects = [";
  const auto names = rc.effects.names();
  for (std::size_t i = 0; i < names.size(); ++i) o << (i ? ", " : "") << q(names[i]);
  o << "]\nkernel = " << q(pfsph::model::to_string(P.kernel_constant)) << "\nmass = " << P.mass << "\nn0 = " << P.n0
    << "\ns_ff = " << P.s_ff << "\ns_sf = " << P.s_sf << "\nviscosity = " << P.mu << "\ngravity = " << P.g
    << "\nalpha = " << P.alpha_deg << "\nkT = " << P.kT << "\nnoise = " << q(pfsph::model::to_string(P.noise))
    << "\nwall_pressure = " << q(pfsph::model::to_string(P.wall_pressure))
    << "\nwall_velocity = " << q(pfsph::model::to_string(P.wall_velocity))
    << "\n\n[eos]\nkind = " << q(pfsph::model::to_string(P.eos.kind)) << "\nc0_sq = " << P.eos.c0_sq
    << "\nrho0 = " << P.eos.rho0 << "\nclamp = " << b(P.eos.clamp);
  if (P.eos.kind == pfsph::model::EosKind::van_der_waals) {
    const pfsph::model::Eos e(P.eos);
    o << "\nkT = " << P.eos.kT << "\na = " << P.eos.a << "\nb = " << P.eos.b << "\nrho_s = " << e.rho_scale();
  }
  o << "\n\n[integrator]\ndt = " << rc.integrator.dt << "\nadaptive = " << b(rc.integrator.adaptive)
    << "\nsafety = " << rc.integrator.safety << "\nlambda = " << rc.integrator.lambda
    << "\nforce = " << b(rc.integrator.force) << "\n\n[run]\n";
  if (rc.end_time)
    o << "end_time = " << *rc.end_time << "\n";
  else
    o << "steps = " << rc.steps << "\n";
  o << "mach_warning = " << rc.mach_warning << "\nmach_limit = " << rc.mach_limit
    << "\n\n[settle]\nsteps = " << rc.settle.steps << "\ndamping = " << rc.settle.damping
    << "\n\n[output]\nevery = " << s.output.every << "\nseries_every = " << s.output.series_every
    << "\nvtu = " << b(s.output.vtu) << "\ncsv_particles = " << b(s.output.csv_particles)
    << "\ncheckpoint_every = " << s.output.checkpoint_every << "\n";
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
