// The table of every scene key: one row per key, with its documentation, its typed default, the
// member it binds to and its checks. From it come the parser of the plain sections (io/scene.cpp reads
// a section by running its rows), the unknown-key validation, the resolved scene (resolved_toml writes
// the rows) and docs/scene-keys.md (`pfsph keys`), so none of them can drift from another.
// The keys of a [[schedule]] or [[particles]] entry are rows too, bound to a member of the Schedule
// or GeneratorSpec the entry is read into (io/scene.cpp reads and writes an entry by running the rows
// of its sections: "schedule", or "particles" and "particles.<type>").
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "io/calibration.hpp"
#include "io/run_output.hpp"
#include "io/scene_table.hpp"

namespace pfsph::io {

std::string toml_string(const std::string& x) {
  std::string r = "\"";
  for (const char c : x) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      r += '\\';
      r += c;
    } else if (c == '\n') {
      r += "\\n";
    } else if (c == '\t') {
      r += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", u);
      r += buf;
    } else {
      r += c;
    }
  }
  return r + "\"";
}

namespace detail {

std::string toml_string(const std::string& x) { return io::toml_string(x); }

std::string toml_vec3(const Vec3& v) {
  std::ostringstream t;
  t << std::setprecision(17) << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return t.str();
}

namespace {

using Bools3 = std::array<bool, 3>;

// How each C++ type is read, written and documented.
double read_value(const Table& t, const std::string& k, double def) { return t.number(k, def); }
std::uint64_t read_value(const Table& t, const std::string& k, std::uint64_t def) { return t.count(k, def); }
bool read_value(const Table& t, const std::string& k, bool def) { return t.boolean(k, def); }
std::string read_value(const Table& t, const std::string& k, const std::string& def) { return t.string(k, def); }
Bools3 read_value(const Table& t, const std::string& k, const Bools3& def) { return t.bools3(k, def); }

const char* bool_text(bool x) { return x ? "true" : "false"; }
void write_value(std::ostream& o, double x) { o << x; }
void write_value(std::ostream& o, std::uint64_t x) { o << x; }
void write_value(std::ostream& o, bool x) { o << bool_text(x); }
void write_value(std::ostream& o, const std::string& x) { o << toml_string(x); }
void write_value(std::ostream& o, const Vec3& x) { o << toml_vec3(x); }
void write_value(std::ostream& o, const Bools3& x) {
  o << "[" << bool_text(x[0]) << ", " << bool_text(x[1]) << ", " << bool_text(x[2]) << "]";
}

template <class T>
std::string type_text();
template <>
std::string type_text<double>() {
  return "number";
}
template <>
std::string type_text<std::uint64_t>() {
  return "integer";
}
template <>
std::string type_text<bool>() {
  return "boolean";
}
template <>
std::string type_text<std::string>() {
  return "string";
}
template <>
std::string type_text<Bools3>() {
  return "array of 3 booleans";
}

template <class T>
std::string default_text(const T& x) {
  std::ostringstream o;  // the default precision: 0.18, 39.2
  write_value(o, x);
  return o.str();
}

/// A check of a read value against the scene read so far: the message of what is wrong, or "".
template <class T>
using Check = std::function<std::string(const T&, const Scene&)>;

Check<double> above(double lo, std::string msg = "must be > 0") {
  return [lo, msg](const double& x, const Scene&) { return x > lo ? "" : msg; };
}
Check<double> at_least(double lo, std::string msg = "must be >= 0") {
  return [lo, msg](const double& x, const Scene&) { return x >= lo ? "" : msg; };
}

/// The documentation columns of a row (type and default are filled from the typed default unless given).
struct Doc {
  std::string section, key, unit, source, meaning, type = {}, default_value = {};
};

/// A key bound to the member `get(scene)` (a lambda returning a reference into Scene), read with
/// the typed default `def`, checked by `check`, written as it is.
template <class T, class Get>
KeyRow bound(Doc d, T def, Get get, Check<T> check = {}) {
  const std::string k = d.key;
  KeyRow r{{d.section, d.key, d.type.empty() ? type_text<T>() : d.type, d.unit,
            d.default_value.empty() ? default_text(def) : d.default_value, d.source, d.meaning},
           {},
           {},
           {},
           {},
           {}};
  r.read = [k, def, get, check](const Table& t, Scene& s) {
    get(s) = read_value(t, k, def);
    if (check)
      if (const std::string why = check(get(s), s); !why.empty()) t.error(k, why);
  };
  r.write = [k, get](std::ostream& o, const Scene& s) {
    o << k << " = ";
    write_value(o, get(s));
    o << "\n";
  };
  return r;
}

/// A key naming one of the choices of a model enum: parse(name) -> E (throws std::invalid_argument
/// with the valid names), name(E) -> const char*.
template <class E, class Get, class Parse, class Name>
KeyRow choice(Doc d, const std::string& def, Get get, Parse parse, Name name) {
  const std::string k = d.key;
  KeyRow r{{d.section, d.key, "string", d.unit, d.default_value.empty() ? "\"" + def + "\"" : d.default_value, d.source,
            d.meaning},
           {},
           {},
           {},
           {},
           {}};
  r.read = [k, def, get, parse](const Table& t, Scene& s) { get(s) = t.parse_enum(k, def, parse); };
  r.write = [k, get, name](std::ostream& o, const Scene& s) { o << k << " = " << toml_string(name(get(s))) << "\n"; };
  return r;
}

/// A key with its own reader and writer (either may be empty).
KeyRow custom(KeyDoc d, std::function<void(const Table&, Scene&)> read,
              std::function<void(std::ostream&, const Scene&)> write) {
  return {std::move(d), std::move(read), std::move(write), {}, {}, {}};
}

/// A [physics] key that acts only through `e`: its docs say so, and setting it without `e` is a warning.
KeyRow acts_through(model::Effect e, KeyRow r) {
  r.effect = e;
  r.doc.meaning += std::string(" Acts only with the effect `") + model::to_string(e) + "` (else a warning).";
  return r;
}

#define PFSPH_AT(member) \
  [](auto& s) -> auto& { return s.member; }

/// s_sf, s_sf_ratio and contact_angle: one of them gives s_sf (the ratio to the resolved s_ff).
void read_s_sf(const Table& t, Scene& s) {
  auto& P = s.run.params;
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
      const double table_s_ff = model::PairParams{}.s_ff;  // the table is measured at the default (its header)
      if (std::abs(P.s_ff - table_s_ff) > 1e-12)
        m << "; the table's s_ff is " << table_s_ff << ", this scene has " << P.s_ff;
      s.warnings.push_back(m.str());
    } catch (const std::invalid_argument& e) {
      t.error("contact_angle", e.what());
    }
  }
  P.s_sf = s.s_sf_ratio ? *s.s_sf_ratio * P.s_ff : t.number("s_sf", 0.0);
  if (P.s_sf < 0.0) t.error(s.s_sf_ratio ? "s_sf_ratio" : "s_sf", "must be >= 0");
}

/// A van der Waals parameter: read (its default is the EosParams one), written only with that law.
KeyRow vdw(Doc d, double def, double model::EosParams::*member) {
  KeyRow r = bound(
      std::move(d), def, [member](auto& s) -> auto& { return s.run.params.eos.*member; });
  auto write = r.write;
  r.write = [write](std::ostream& o, const Scene& s) {
    if (s.run.params.eos.kind == model::EosKind::van_der_waals) write(o, s);
  };
  return r;
}

// ---------------------------------------------------------------------------------------------
// Keys of the entries of [[schedule]] (Schedule) and [[particles]] (GeneratorSpec).

template <class E>
EntryKey<E>& entry_key(KeyRow& r);
template <>
EntryKey<Schedule>& entry_key<Schedule>(KeyRow& r) {
  return r.schedule;
}
template <>
EntryKey<GeneratorSpec>& entry_key<GeneratorSpec>(KeyRow& r) {
  return r.generator;
}

/// An entry key's default: a value, computed from the scene and the entry's earlier stages, or
/// neither (the key is required).
template <class E, class T>
struct Default {
  std::optional<T> value = {};
  std::function<T(const Scene&, const E&)> from = {};
  std::optional<T> at(const Scene& s, const E& e) const { return from ? std::optional<T>(from(s, e)) : value; }
};

double read_entry_value(const Table& t, const std::string& k, const std::optional<double>& def) {
  return def ? t.number(k, *def) : t.required_number(k);
}
Vec3 read_entry_value(const Table& t, const std::string& k, const std::optional<Vec3>& def) {
  return def ? t.vec3(k, *def) : t.required_vec3(k);
}
std::string read_entry_value(const Table& t, const std::string& k, const std::optional<std::string>& def) {
  return def ? t.string(k, *def) : t.required_string(k);
}
template <>
std::string type_text<Vec3>() {
  return "array of 3 numbers";
}

/// A check of an entry's value against the entry read so far: the message of what is wrong, or "".
template <class E, class T>
using EntryCheck = std::function<std::string(const T&, const E&)>;

/// An entry key with its own reader and writer (either may be empty) at `stage`.
template <class E>
KeyRow entry_custom(KeyDoc d, int stage, std::function<void(const Table&, const Scene&, E&)> read,
                    std::function<void(std::ostream&, const E&)> write) {
  KeyRow r{std::move(d), {}, {}, {}, {}, {}};
  auto& x = entry_key<E>(r);
  x.stage = stage;
  x.read = std::move(read);
  x.write = std::move(write);
  return r;
}

/// An entry key bound to the member `get(entry)`, read with the default `def`, checked by `check`.
template <class E, class T, class Get>
KeyRow entry(Doc d, int stage, Default<E, T> def, Get get, EntryCheck<E, T> check = {}) {
  const std::string k = d.key;
  const std::string def_text = !d.default_value.empty() ? d.default_value
                               : def.value              ? default_text(*def.value)
                                                        : std::string("required");
  KeyRow r = entry_custom<E>(
      {d.section, d.key, d.type.empty() ? type_text<T>() : d.type, d.unit, def_text, d.source, d.meaning}, stage,
      [k, def, get](const Table& t, const Scene& s, E& e) { get(e) = read_entry_value(t, k, def.at(s, e)); },
      [k, get](std::ostream& o, const E& e) {
        o << k << " = ";
        write_value(o, get(e));
        o << "\n";
      });
  if (check)
    entry_key<E>(r).check = [k, get, check](const Table& t, const E& e) {
      if (const std::string why = check(get(e), e); !why.empty()) t.error(k, why);
    };
  return r;
}

/// An entry key naming one of the choices of an enum (parse: throws std::invalid_argument with the
/// valid names); `def` unset: the key is required.
template <class E, class Get, class Parse, class Name>
KeyRow entry_choice(Doc d, int stage, std::optional<std::string> def, Get get, Parse parse, Name name) {
  const std::string k = d.key;
  return entry_custom<E>(
      {d.section, d.key, "string", d.unit,
       !d.default_value.empty() ? d.default_value
       : def                    ? "\"" + *def + "\""
                                : std::string("required"),
       d.source, d.meaning},
      stage,
      [k, def, get, parse](const Table& t, const Scene&, E& e) {
        if (!def) t.required_string(k);
        get(e) = t.parse_enum(k, def.value_or(""), parse);
      },
      [k, get, name](std::ostream& o, const E& e) { o << k << " = " << toml_string(name(get(e))) << "\n"; });
}

// The schedule's choices.
constexpr const char* schedule_kind_key = "kind";  // named by the kind-specific keys' messages
const char* to_string(Schedule::Kind k) { return k == Schedule::Kind::ramp ? "ramp" : "steps"; }
Schedule::Kind parse_schedule_kind(const std::string& s) {
  for (auto k : {Schedule::Kind::ramp, Schedule::Kind::steps})
    if (s == to_string(k)) return k;
  throw std::invalid_argument("expected 'ramp' or 'steps', got '" + s + "'");
}
const char* to_string(Schedule::Clock c) { return c == Schedule::Clock::step ? "step" : "time"; }
Schedule::Clock parse_schedule_clock(const std::string& s) {
  for (auto c : {Schedule::Clock::step, Schedule::Clock::time})
    if (s == to_string(c)) return c;
  throw std::invalid_argument("expected 'step' or 'time', got '" + s + "'");
}

/// A key that belongs to schedules of one kind (read and written only there; refused elsewhere).
KeyRow only_for(Schedule::Kind kind, KeyRow r) {
  r.schedule.applies = [kind](const Schedule& s) { return s.kind == kind; };
  r.schedule.applies_when = std::string(schedule_kind_key) + " = " + toml_string(to_string(kind));
  return r;
}

/// The value a schedule of `q` starts from unless `from` is given: the parameter's resolved value.
double base_value(const model::ModelParams& p, ScheduledParam q) {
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

}  // namespace

const KeyRow& scheduled_row(ScheduledParam p) {
  const char* key = "";
  switch (p) {
    case ScheduledParam::alpha:
      key = "alpha";
      break;
    case ScheduledParam::g:
      key = "gravity";
      break;
    case ScheduledParam::s_sf:
      key = "s_sf";
      break;
    case ScheduledParam::kT:
      key = "kT";
      break;
  }
  for (const auto& r : key_rows())
    if (r.doc.section == "physics" && r.doc.key == key) return r;
  throw std::logic_error(std::string("scheduled_row: no [physics] row '") + key + "'");
}

namespace {

/// A schedule's number bound to `member`: required, belonging to schedules of `kind`.
KeyRow schedule_number(Schedule::Kind kind, Doc d, double Schedule::*member, EntryCheck<Schedule, double> check = {}) {
  return only_for(kind, entry<Schedule, double>(
                            std::move(d), 2, {}, [member](auto& s) -> auto& { return s.*member; }, check));
}

// The generators' choices.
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
const char* kind_name(Kind k) { return k == Kind::fluid ? "fluid" : "solid"; }

/// The generator types: the sections "particles.<type>" in table order.
std::vector<std::string> generator_types() {
  std::vector<std::string> out;
  for (const auto& r : key_rows())
    if (r.doc.section.rfind("particles.", 0) == 0) {
      const std::string type = r.doc.section.substr(std::string("particles.").size());
      if (std::find(out.begin(), out.end(), type) == out.end()) out.push_back(type);
    }
  return out;
}

std::string check_generator_type(const std::string& type, const GeneratorSpec&) {
  const auto types = generator_types();
  if (std::find(types.begin(), types.end(), type) != types.end()) return "";
  std::string list;
  for (std::size_t i = 0; i < types.size(); ++i)
    list += (i == 0 ? "" : i + 1 == types.size() ? " or " : ", ") + types[i];
  return "unknown generator type '" + type + "' (expected " + list + ")";
}

std::string xy_above_lo(const Vec3& hi, const GeneratorSpec& g) {
  for (int d = 0; d < 2; ++d)
    if (!(hi[d] > g.lo[d])) return "must exceed lo in x and y";
  return "";
}

// Keys several generator types share (a row per type: their docs differ), each at its stage.
KeyRow lattice_key(const std::string& section, const std::string& meaning) {
  return entry_choice<GeneratorSpec>({section, "lattice", "-", "model.md §1", meaning}, 1,
                                     std::string(to_string(GeneratorSpec{}.lattice)), PFSPH_AT(lattice), parse_lattice,
                                     [](Lattice l) { return to_string(l); });
}
KeyRow spacing_key(const std::string& section) {
  return entry<GeneratorSpec, double>(
      {section, "spacing", "h", "model.md §1", "Lattice constant.", {}, "from n0/mass"}, 1,
      {{},
       [](const Scene& s, const GeneratorSpec& g) {
         return default_spacing(g.lattice, s.run.params.n0, s.run.params.mass);
       }},
      PFSPH_AT(spacing), [](const double& a, const GeneratorSpec&) { return a > 0.0 ? "" : "must be > 0"; });
}
KeyRow velocity_key(const std::string& section, int stage, const std::string& source, const std::string& meaning) {
  return entry<GeneratorSpec, Vec3>({section, "velocity", "h/t", source, meaning}, stage,
                                    {Vec3(GeneratorSpec{}.velocity)}, PFSPH_AT(velocity));
}
/// A plate's or film's x-y corner, defaulting to the domain's.
KeyRow xy_key(const std::string& section, const std::string& key, const std::string& meaning,
              Vec3 GeneratorSpec::*member, Vec3 model::Box::*corner, EntryCheck<GeneratorSpec, Vec3> check = {}) {
  KeyRow r = entry_custom<GeneratorSpec>(
      {section, key, "array of 2 numbers", "h", "domain x-y", "-", meaning}, 3,
      [key, member, corner](const Table& t, const Scene& s, GeneratorSpec& g) {
        const Vec3& c = s.run.box.*corner;
        g.*member = Vec3(c[0], c[1], 0.0);
        if (t.has(key)) {
          const auto v = t.numbers(key, 2);
          g.*member = Vec3(v[0], v[1], 0.0);
        }
      },
      [key, member](std::ostream& o, const GeneratorSpec& g) {
        o << key << " = [" << (g.*member)[0] << ", " << (g.*member)[1] << "]\n";
      });
  if (check)
    r.generator.check = [key, member, check](const Table& t, const GeneratorSpec& g) {
      if (const std::string why = check(g.*member, g); !why.empty()) t.error(key, why);
    };
  return r;
}

/// The default name from the scene file's stem: every character a name may not hold becomes '_'.
std::string name_from_file(const std::string& stem) {
  std::string n = stem;
  for (char& c : n)
    if (!scene_name_char(c)) c = '_';
  if (n.empty() || n == "." || n == "..") return "scene";
  if (n[0] == '.' || n[0] == '-') n[0] = '_';
  return n;
}

}  // namespace

const std::vector<KeyRow>& key_rows() {
  using model::ModelParams;
  static const std::vector<KeyRow> rows = {
      custom(
          {"scene", "name", "string", "-", "file name", "-",
           "Name used in outputs and messages; `pfsph run` writes to output/<name>, so it is a plain folder "
           "name: letters, digits and . _ + - only, not starting with . or - (the default, the file's name "
           "without .toml, has any other character replaced by _)."},
          [](const Table& t, Scene& s) {
            if (t.has("name")) {
              s.name = t.string("name", "");
              if (const std::string why = io::scene_name_problem(s.name); !why.empty()) t.error("name", why);
            } else {
              s.name = name_from_file(std::filesystem::path(t.file()).stem().string());
            }
          },
          [](std::ostream& o, const Scene& s) { o << "name = " << toml_string(s.name) << "\n"; }),
      bound<std::string>({"scene", "description", "-", "-", "Free text, copied into provenance.", {}, "\"\""}, "",
                         PFSPH_AT(description)),
      custom(
          {"scene", "seed", "integer", "-", std::to_string(RunConfig{}.seed), "model.md §7",
           "Seed of the counter-based noise generator (Philox key)."},
          [](const Table& t, Scene& s) {
            const auto seed = t.integer_in("seed", static_cast<std::int64_t>(RunConfig{}.seed), 0,
                                           std::numeric_limits<std::int64_t>::max());
            s.run.seed = static_cast<std::uint64_t>(seed);
          },
          [](std::ostream& o, const Scene& s) { o << "seed = " << s.run.seed << "\n"; }),

      custom(
          {"domain", "lo", "array of 3 numbers", "h", "required", "model.md §12a", "Lower corner of the box."},
          [](const Table& t, Scene& s) { s.run.box.lo = t.required_vec3("lo"); },
          [](std::ostream& o, const Scene& s) { o << "lo = " << toml_vec3(s.run.box.lo) << "\n"; }),
      custom(
          {"domain", "hi", "array of 3 numbers", "h", "required", "model.md §12a", "Upper corner of the box."},
          [](const Table& t, Scene& s) { s.run.box.hi = t.required_vec3("hi"); },
          [](std::ostream& o, const Scene& s) { o << "hi = " << toml_vec3(s.run.box.hi) << "\n"; }),
      bound<Bools3>({"domain", "periodic", "-", "model.md §12a",
                     "Periodic (minimum image) or open (unbounded) per axis; a periodic axis must be at least 2h."},
                    {false, false, false}, PFSPH_AT(run.box.periodic)),

      custom(
          {"physics", "effects", "array of strings", "-", "required", "model.md §5",
           "Terms computed: " + model::effect_names_list() + ". Absent terms are not computed."},
          [](const Table& t, Scene& s) {
            if (!t.has("effects"))
              fail(t.file(), "physics.effects", "is required: the list of terms to compute", &t.value());
            try {
              s.run.effects = model::EffectSet::from_names(t.strings("effects"));
            } catch (const std::invalid_argument& e) {
              t.error("effects", e.what());
            }
          },
          [](std::ostream& o, const Scene& s) {
            o << "effects = [";
            const auto names = s.run.effects.names();
            for (std::size_t i = 0; i < names.size(); ++i) o << (i ? ", " : "") << toml_string(names[i]);
            o << "]\n";
          }),
      choice<model::KernelConstant>(
          {"physics", "kernel", "-", "model.md §2", "Kernel constant: exact 9/(40 pi) or literature 81/(359 pi)."},
          model::to_string(model::ModelParams{}.kernel_constant), PFSPH_AT(run.params.kernel_constant),
          model::parse_kernel_constant, [](model::KernelConstant k) { return model::to_string(k); }),
      bound<double>({"physics", "mass", "m", "model.md §1", "Particle mass (operator tests scale it as n0 dx^3)."},
                    model::PairParams{}.mass, PFSPH_AT(run.params.mass), above(0.0)),
      bound<double>({"physics", "n0", "m/h^3", "model.md §1", "Reference density; sets the default lattice spacing."},
                    ModelParams{}.n0, PFSPH_AT(run.params.n0), above(0.0)),
      bound<double>({"physics", "s_ff", "m h/t^2", "model.md §6, §13", "Fluid-fluid interaction strength (eq. 3)."},
                    model::PairParams{}.s_ff, PFSPH_AT(run.params.s_ff), at_least(0.0)),
      acts_through(
          model::Effect::adhesion,
          custom({"physics", "s_sf", "number", "m h/t^2", default_text(model::PairParams{}.s_sf), "model.md §6, §13",
                  "Fluid-solid interaction strength (eq. 3)."},
                 read_s_sf, [](std::ostream& o, const Scene& s) { o << "s_sf = " << s.run.params.s_sf << "\n"; })),
      acts_through(model::Effect::adhesion, custom({"physics", "s_sf_ratio", "number", "-", "unset", "model.md §13",
                                                    "s_sf as a ratio to s_ff (exclusive with s_sf)."},
                                                   {}, {})),  // read with s_sf
      acts_through(
          model::Effect::adhesion,
          custom(
              {"physics", "contact_angle", "number", "degree", "unset", "docs/reports/verification.md (contact-angle)",
               "Wettability as a target static angle: s_sf/s_ff from the shipped calibration table (exclusive with "
               "s_sf, s_sf_ratio; the uncertainty is reported)."},
              {}, {})),  // read with s_sf
      acts_through(model::Effect::viscosity, bound<double>({"physics", "viscosity", "m/(h t)", "model.md §5, §13",
                                                            "Dynamic viscosity mu (eq. 2), >= 0."},
                                                           model::PairParams{}.mu, PFSPH_AT(run.params.mu),
                                                           [](const double& mu, const Scene&) {
                                                             return mu < 0.0 ? "must be >= 0 (got " +
                                                                                   std::to_string(mu) + ")"
                                                                             : std::string();
                                                           })),
      acts_through(model::Effect::gravity,
                   bound<double>({"physics", "gravity", "h/t^2", "model.md §8, §13", "Magnitude of g."},
                                 ModelParams{}.g, PFSPH_AT(run.params.g),
                                 at_least(0.0, "is a magnitude and must be >= 0 (its direction comes from alpha)"))),
      acts_through(model::Effect::gravity,
                   bound<double>({"physics", "alpha", "degree", "model.md §8",
                                  "Plate inclination: g = |g| (sin a, 0, -cos a), +x downhill."},
                                 ModelParams{}.alpha_deg, PFSPH_AT(run.params.alpha_deg),
                                 [](const double& a, const Scene&) {
                                   return a < -180.0 || a > 180.0 ? "must lie in [-180, 180] degrees" : "";
                                 })),
      acts_through(model::Effect::kolmogorov,
                   bound<double>({"physics", "kolmogorov_amplitude", "h/t^2", "docs/model.md §5a",
                                  "Amplitude A of the Kolmogorov forcing a_x = A sin(2 pi (z - lo_z)/L_z)."},
                                 ModelParams{}.kolmogorov_amplitude, PFSPH_AT(run.params.kolmogorov_amplitude),
                                 [](const double&, const Scene&) { return std::string(); })),
      acts_through(model::Effect::noise, bound<double>({"physics", "kT", "m h^2/t^2", "model.md §7",
                                                        "Thermal energy kT* of the noise (eq. 16)."},
                                                       model::PairParams{}.kT, PFSPH_AT(run.params.kT), at_least(0.0))),
      acts_through(model::Effect::noise,
                   choice<model::NoiseVariant>(
                       {"physics", "noise", "-", "model.md §7",
                        "Noise variant: consistent (FDT with Morris) or paper (eq. 15-16 as printed)."},
                       model::to_string(model::PairParams{}.noise), PFSPH_AT(run.params.noise),
                       model::parse_noise_variant, [](model::NoiseVariant v) { return model::to_string(v); })),
      acts_through(model::Effect::noise, choice<model::NoiseDistribution>(
                                             {"physics", "noise_distribution", "-", "model.md §7",
                                              "Distribution of the noise's variates: gaussian (standard normals) or "
                                              "uniform (sqrt(3)(2u-1), zero mean, "
                                              "unit variance, as Groot-Warren DPD; cheaper)."},
                                             model::to_string(model::PairParams{}.noise_distribution),
                                             PFSPH_AT(run.params.noise_distribution), model::parse_noise_distribution,
                                             [](model::NoiseDistribution d) { return model::to_string(d); })),
      choice<model::WallPressure>(
          {"physics", "wall_pressure", "-", "model.md §8",
           "Fluid-wall pressure: mirror (wall takes P_i, rho_i), conservative (wall adds no P_j/rho_j^2 term; "
           "energy-conserving) or summed (wall has its own density and EOS pressure; energy-conserving, used by the "
           "verification cases)."},
          model::to_string(model::PairParams{}.wall_pressure), PFSPH_AT(run.params.wall_pressure),
          model::parse_wall_pressure, [](model::WallPressure w) { return model::to_string(w); }),
      choice<model::WallVelocity>(
          {"physics", "wall_velocity", "-", "model.md §8; docs/paper-departures.md E7",
           "Wall particle's velocity in the viscous and noise terms: wall (its prescribed velocity), mirrored (2 "
           "v_wall - v_i: doubled fluid-wall friction, no-slip at the wall surface; used by the channel-flow cases) or "
           "morris (v_wall - (d_j/d_i)(v_i - v_wall) from the fluid's distance d_i to the plate surface and the wall "
           "particle's d_j behind it, friction factor min(1.5, 1 + d_j/d_i): Morris, Fox & Zhu 1997; every solid "
           "must belong to a plate)."},
          model::to_string(model::PairParams{}.wall_velocity), PFSPH_AT(run.params.wall_velocity),
          model::parse_wall_velocity, [](model::WallVelocity w) { return model::to_string(w); }),
      bound<double>({"physics", "morris_beta_max", "-", "model.md §8",
                     "wall_velocity = morris: the cap beta_max on the friction factor min(beta_max, 1 + d_j/d_i), "
                     ">= 1; Morris, Fox & Zhu (1997) use 1.5 (docs/paper-departures.md E7)."},
                    model::PairParams{}.morris_beta_max, PFSPH_AT(run.params.morris_beta_max),
                    [](const double& b, const Scene&) {
                      return b >= 1.0 ? std::string() : "must be >= 1 (got " + std::to_string(b) + ")";
                    }),

      choice<model::WallRepulsion>(
          {"physics", "wall_repulsion", "-", "docs/paper-departures.md E10",
           "A force of the plates themselves on a fluid particle behind a plate's surface: none (the default, model.md "
           "§8: the pair terms alone hold the fluid out) or plane (a harmonic backstop a = n (K/m) p on the "
           "penetration p behind the surface, the same at every point of the plate, so that no fluid particle can "
           "slip between the wall particles; conservative, its energy counted in E_total; adds the time-step bound "
           "0.25/sqrt(K/m))."},
          model::to_string(model::ModelParams{}.wall_repulsion), PFSPH_AT(run.params.wall_repulsion),
          model::parse_wall_repulsion, [](model::WallRepulsion w) { return model::to_string(w); }),
      bound<double>({"physics", "wall_repulsion_stiffness", "1/t^2", "docs/paper-departures.md E10",
                     "wall_repulsion = plane: K/m of the backstop, > 0; the default 36 = 4 c0^2/h_M^2 (c0 = 1, h_M = "
                     "h/3) puts its time-step bound 0.25/sqrt(K/m) = 0.0417 at half the sound-speed bound, above the "
                     "default dt, and stops a particle arriving at up to Mach 0.7 before the top layer's centres."},
                    model::ModelParams{}.wall_repulsion_stiffness, PFSPH_AT(run.params.wall_repulsion_stiffness),
                    [](const double& k, const Scene&) {
                      return k > 0.0 && std::isfinite(k) ? std::string()
                                                         : "must be > 0 and finite (got " + std::to_string(k) + ")";
                    }),

      choice<model::EosKind>({"eos", "kind", "-", "model.md §4", "Equation of state: linear or van_der_waals."},
                             model::to_string(model::EosParams{}.kind), PFSPH_AT(run.params.eos.kind),
                             model::parse_eos_kind, [](model::EosKind k) { return model::to_string(k); }),
      bound<double>({"eos", "c0_sq", "h^2/t^2", "model.md §4", "Linear law: squared sound speed c0^2."},
                    model::EosParams{}.c0_sq, PFSPH_AT(run.params.eos.c0_sq), above(0.0)),
      custom(
          {"eos", "rho0", "number", "m/h^3", "n0 - 8.05 s_ff/c0^2 with cohesion, else n0", "model.md §4",
           "Density where P = 0; derived from the resolved s_ff unless set."},
          [](const Table& t, Scene& s) {
            auto& P = s.run.params;
            P.rho0_explicit = t.has("rho0");
            if (const auto r = t.opt_number("rho0")) {
              if (!(*r > 0.0)) t.error("rho0", "must be > 0");
              P.eos.rho0 = *r;
            } else {
              P.eos.rho0 = model::default_rho0(P, s.run.effects);
            }
          },
          [](std::ostream& o, const Scene& s) { o << "rho0 = " << s.run.params.eos.rho0 << "\n"; }),
      bound<bool>({"eos", "clamp", "-", "model.md §4", "Clamp P at >= 0."}, model::EosParams{}.clamp,
                  PFSPH_AT(run.params.eos.clamp)),
      vdw({"eos", "kT", "-", "paper eq. 5", "van der Waals kT."}, model::EosParams{}.kT, &model::EosParams::kT),
      vdw({"eos", "a", "-", "paper eq. 5", "van der Waals a."}, model::EosParams{}.a, &model::EosParams::a),
      vdw({"eos", "b", "-", "paper eq. 5", "van der Waals b.", {}, "1/3"}, model::EosParams{}.b, &model::EosParams::b),
      custom(
          {"eos", "rho_s", "number", "m/h^3", "rho0/2.306 (P(rho0) = 0)", "model.md §4",
           "van der Waals density scale of the reduced density rho/rho_s; 1 is the paper's literal law (refused)."},
          [](const Table& t, Scene& s) {
            s.run.params.eos.rho_s = t.number("rho_s", 0.0);
            if (s.run.params.eos.rho_s < 0.0) t.error("rho_s", "must be > 0");
          },
          [](std::ostream& o, const Scene& s) {
            if (s.run.params.eos.kind != model::EosKind::van_der_waals) return;
            o << "rho_s = " << model::Eos(s.run.params.eos).rho_scale() << "\n";
          }),

      bound<double>({"integrator", "dt", "t", "model.md §9, §13", "Time step (adaptive: its upper limit)."},
                    IntegratorConfig{}.dt, PFSPH_AT(run.integrator.dt), above(0.0)),
      bound<bool>({"integrator", "adaptive", "-", "model.md §9", "dt = safety x min(stability bounds) each step."},
                  IntegratorConfig{}.adaptive, PFSPH_AT(run.integrator.adaptive)),
      bound<double>({"integrator", "safety", "-", "model.md §9", "Factor on the bounds for the adaptive step."},
                    IntegratorConfig{}.safety, PFSPH_AT(run.integrator.safety),
                    [](const double& x, const Scene&) { return x > 0.0 && x <= 1.0 ? "" : "must lie in (0, 1]"; }),
      bound<double>({"integrator", "lambda", "-", "model.md §9", "Velocity prediction v~ = v + lambda dt a."},
                    IntegratorConfig{}.lambda, PFSPH_AT(run.integrator.lambda),
                    [](const double& x, const Scene&) { return x < 0.0 || x > 1.0 ? "must lie in [0, 1]" : ""; }),
      bound<bool>({"integrator", "force", "-", "model.md §9", "Run a fixed dt beyond the stability bounds anyway."},
                  IntegratorConfig{}.force, PFSPH_AT(run.integrator.force)),

      custom(
          {"run", "steps", "integer", "-", "required unless end_time", "-", "Measured steps (after settling)."},
          [](const Table& t, Scene& s) { s.run.steps = t.count("steps", 0); },
          [](std::ostream& o, const Scene& s) {
            if (!s.run.end_time) o << "steps = " << s.run.steps << "\n";
          }),
      custom(
          {"run", "end_time", "number", "t", "unset", "-", "Run this long after settling instead of a step count."},
          [](const Table& t, Scene& s) {
            s.run.end_time = t.opt_number("end_time");
            if (t.has("steps") == t.has("end_time"))
              fail(t.file(), "run", "give exactly one of steps and end_time", &t.value());
            if (s.run.end_time && !(*s.run.end_time > 0.0)) t.error("end_time", "must be > 0");
          },
          [](std::ostream& o, const Scene& s) {
            if (s.run.end_time) o << "end_time = " << *s.run.end_time << "\n";
          }),
      bound<double>({"run", "mach_warning", "-", "model.md §10", "Warn when max|v|/c exceeds this."},
                    RunConfig{}.mach_warning, PFSPH_AT(run.mach_warning), above(0.0)),
      bound<double>(
          {"run", "mach_limit", "-", "model.md §10", "Stop (invariant violation) when max|v|/c exceeds this."},
          RunConfig{}.mach_limit, PFSPH_AT(run.mach_limit),
          [](const double& x, const Scene& s) { return x > s.run.mach_warning ? "" : "must exceed mach_warning"; }),

      bound<std::uint64_t>({"settle", "steps", "-", "model.md §9", "Damped settling steps before the measured run."},
                           SettleConfig{}.steps, PFSPH_AT(run.settle.steps)),
      bound<double>({"settle", "damping", "-", "model.md §9", "During settling v <- (1 - damping) v after each step."},
                    SettleConfig{}.damping, PFSPH_AT(run.settle.damping),
                    [](const double& x, const Scene&) { return x < 0.0 || x >= 1.0 ? "must lie in [0, 1)" : ""; }),

      entry_choice<Schedule>({"schedule", "parameter", "-", "model.md §9", "alpha, g, s_sf or kT."}, 0, std::nullopt,
                             PFSPH_AT(param), parse_scheduled_param, [](ScheduledParam q) { return to_string(q); }),
      entry_choice<Schedule>(
          {"schedule", schedule_kind_key, "-", "model.md §9", "ramp (linear) or steps (increments)."}, 0,
          std::string(to_string(Schedule{}.kind)), PFSPH_AT(kind), parse_schedule_kind,
          [](Schedule::Kind k) { return to_string(k); }),
      entry_choice<Schedule>({"schedule", "clock", "-", "model.md §9", "Measure start/end/every in steps or in time."},
                             0, std::string(to_string(Schedule{}.clock)), PFSPH_AT(clock), parse_schedule_clock,
                             [](Schedule::Clock c) { return to_string(c); }),
      entry<Schedule, double>({"schedule", "start", "step or t", "model.md §9", "When the schedule begins."}, 0,
                              {Schedule{}.start}, PFSPH_AT(start),
                              [](const double& x, const Schedule&) { return x < 0.0 ? "must be >= 0" : ""; }),
      schedule_number(
          Schedule::Kind::ramp,
          {"schedule",
           "end",
           "step or t",
           "model.md §9",
           "Ramp: when the value reaches `to`.",
           {},
           "required for ramp"},
          &Schedule::end,
          [](const double& x, const Schedule& sc) { return x > sc.start ? "" : "must be later than start"; }),
      entry<Schedule, double>(
          {"schedule", "from", "unit of the parameter", "model.md §9", "Value at start.", {}, "the parameter's value"},
          1, {{}, [](const Scene& s, const Schedule& sc) { return base_value(s.run.params, sc.param); }},
          PFSPH_AT(from)),
      schedule_number(Schedule::Kind::ramp,
                      {"schedule",
                       "to",
                       "unit of the parameter",
                       "model.md §9",
                       "Ramp: value at end (held after).",
                       {},
                       "required for ramp"},
                      &Schedule::to),
      schedule_number(Schedule::Kind::steps,
                      {"schedule",
                       "every",
                       "step or t",
                       "model.md §9",
                       "Steps: interval between increments.",
                       {},
                       "required for steps"},
                      &Schedule::every, [](const double& x, const Schedule&) { return x > 0.0 ? "" : "must be > 0"; }),
      schedule_number(
          Schedule::Kind::steps,
          {"schedule", "by", "unit of the parameter", "model.md §9", "Steps: increment.", {}, "required for steps"},
          &Schedule::by),
      only_for(Schedule::Kind::steps,
               entry_custom<Schedule>(
                   {"schedule", "limit", "number", "unit of the parameter", "unset", "model.md §9",
                    "Steps: value not passed."},
                   2, [](const Table& t, const Scene&, Schedule& sc) { sc.limit = t.opt_number("limit"); },
                   [](std::ostream& o, const Schedule& sc) {
                     if (sc.limit) o << "limit = " << *sc.limit << "\n";
                   })),

      bound<std::uint64_t>({"output", "every", "steps", "-", "VTU frame cadence.", {}, "0 (first and last frame)"},
                           OutputSpec{}.every, PFSPH_AT(output.every)),
      bound<std::uint64_t>({"output", "series_every", "steps", "-", "Time-series row cadence."},
                           OutputSpec{}.series_every, PFSPH_AT(output.series_every),
                           [](const std::uint64_t& n, const Scene&) { return n == 0 ? "must be >= 1" : ""; }),
      bound<bool>({"output", "vtu", "-", "-", "Write VTU frames and the PVD index."}, OutputSpec{}.vtu,
                  PFSPH_AT(output.vtu)),
      bound<bool>({"output", "csv_particles", "-", "-", "Also write each frame's particles as CSV."},
                  OutputSpec{}.csv_particles, PFSPH_AT(output.csv_particles)),
      bound<std::uint64_t>(
          {"output", "checkpoint_every", "steps", "model.md §9", "Checkpoint cadence.", {}, "0 (end and signals only)"},
          OutputSpec{}.checkpoint_every, PFSPH_AT(output.checkpoint_every)),

      entry<GeneratorSpec, std::string>(
          {"particles", "type", "-", "model.md §1, §8", "block, drop, cap, plate, film or csv."}, 0, {}, PFSPH_AT(type),
          check_generator_type),
      entry_choice<GeneratorSpec>({"particles.block", "kind", "-", "model.md §1", "fluid or solid."}, 2,
                                  std::string(kind_name(GeneratorSpec{}.kind)), PFSPH_AT(kind), parse_kind, kind_name),
      lattice_key("particles.block", "fcc (cube side 0.4673 h) or sc (0.2944 h)."),
      spacing_key("particles.block"),
      entry<GeneratorSpec, Vec3>({"particles.block", "lo", "h", "-", "Lower corner of the block."}, 3, {},
                                 PFSPH_AT(lo)),
      entry<GeneratorSpec, Vec3>({"particles.block", "hi", "h", "-", "Upper corner of the block."}, 3, {}, PFSPH_AT(hi),
                                 [](const Vec3& hi, const GeneratorSpec& g) {
                                   for (int d = 0; d < 3; ++d)
                                     if (!(hi[d] > g.lo[d])) return "must exceed lo on every axis";
                                   return "";
                                 }),
      velocity_key("particles.block", 4, "-", "Initial velocity."),
      lattice_key("particles.drop", "Lattice the sphere is cut from."),
      spacing_key("particles.drop"),
      entry<GeneratorSpec, Vec3>({"particles.drop", "centre", "h", "model.md §11", "Centre of the sphere."}, 2, {},
                                 PFSPH_AT(centre)),
      entry<GeneratorSpec, double>({"particles.drop", "radius", "h", "model.md §11", "Radius of the sphere."}, 2, {},
                                   PFSPH_AT(radius),
                                   [](const double& r, const GeneratorSpec&) { return r > 0.0 ? "" : "must be > 0"; }),
      velocity_key("particles.drop", 4, "-", "Initial velocity."),
      entry<GeneratorSpec, double>(
          {"particles.cap", "surface", "h", "model.md §8", "Height of the wall surface the cap lies on."}, 2, {},
          PFSPH_AT(surface)),
      entry_custom<GeneratorSpec>(
          {"particles.cap", "centre", "array of 2 numbers", "h", "domain x-y centre", "model.md §11",
           "x-y of the centre of the cap's base."},
          2,
          [](const Table& t, const Scene& s, GeneratorSpec& g) {
            const auto& b = s.run.box;
            g.centre = Vec3(0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]), 0.0);
            if (t.has("centre")) {
              const auto v = t.numbers("centre", 2);
              g.centre = Vec3(v[0], v[1], 0.0);
            }
          },
          [](std::ostream& o, const GeneratorSpec& g) {
            o << "centre = [" << g.centre[0] << ", " << g.centre[1] << "]\n";
          }),
      entry<GeneratorSpec, double>({"particles.cap", "radius", "h", "model.md §11",
                                    "Radius of the sphere of the cap's volume (a drop of this radius, spread)."},
                                   2, {}, PFSPH_AT(radius),
                                   [](const double& r, const GeneratorSpec&) { return r > 0.0 ? "" : "must be > 0"; }),
      entry<GeneratorSpec, double>(
          {"particles.cap", "angle", "degrees", "model.md §10", "Contact angle of the cap with the surface."}, 2, {},
          PFSPH_AT(angle),
          [](const double& a,
             const GeneratorSpec&) { return a > 0.0 && a < 180.0 ? "" : "must lie strictly between 0 and 180 degrees"; }),
      lattice_key("particles.cap", "Lattice the cap is cut from (continuing a plate's on the domain's x-y)."),
      spacing_key("particles.cap"),
      velocity_key("particles.cap", 4, "-", "Initial velocity."),
      entry<GeneratorSpec, double>({"particles.plate", "surface", "h", "model.md §8",
                                    "Height of the wall surface (half a layer beyond the outer solid layer)."},
                                   2, {}, PFSPH_AT(surface)),
      entry<GeneratorSpec, std::string>({"particles.plate", "side", "-", "model.md §8",
                                         "Solid below the surface (floor) or above it (fracture's upper wall)."},
                                        4, {GeneratorSpec{}.side}, PFSPH_AT(side),
                                        [](const std::string& side, const GeneratorSpec&) {
                                          return side == "below" || side == "above"
                                                     ? ""
                                                     : "expected 'below' or 'above', got '" + side + "'";
                                        }),
      entry_custom<GeneratorSpec>(
          {"particles.plate", "layers", "integer", "-", "enough for >= 4 layers and >= h", "model.md §8",
           "Solid layers."},
          5,
          [](const Table& t, const Scene& s, GeneratorSpec& g) {
            const double h = s.run.params.h;
            const double d = layer_spacing(g.lattice, g.spacing);
            const auto auto_layers = std::max<std::int64_t>(4, static_cast<std::int64_t>(std::ceil(h / d - 1e-9)));
            const auto layers = t.integer("layers", auto_layers);
            if (layers > 1000000)  // read into an int; 10^6 layers of any lattice are far beyond the particle limit
              t.error("layers", "must lie in [4, 1000000] (got " + std::to_string(layers) + ")");
            if (layers < 4 || layers * d < h - 1e-9)
              t.error("layers", "a wall needs at least 4 layers and a thickness of at least h (model.md §8): " +
                                    std::to_string(layers) + " layers of " + std::to_string(d) + " h");
            g.layers = static_cast<int>(layers);
          },
          [](std::ostream& o, const GeneratorSpec& g) { o << "layers = " << g.layers << "\n"; }),
      lattice_key("particles.plate", "fcc or sc."),
      spacing_key("particles.plate"),
      xy_key("particles.plate", "lo", "x-y lower corner.", &GeneratorSpec::lo, &model::Box::lo),
      xy_key("particles.plate", "hi", "x-y upper corner.", &GeneratorSpec::hi, &model::Box::hi, xy_above_lo),
      velocity_key("particles.plate", 6, "model.md §8", "Prescribed wall velocity (rigid translation)."),
      entry<GeneratorSpec, double>(
          {"particles.plate", "jitter", "-", "issue 17 item 3",
           "Each solid site displaced by a uniform random vector in [-j d, j d]^3, d the lattice's nearest-neighbour "
           "distance (fcc: spacing / sqrt 2), from the counter-based generator keyed by the scene seed, the "
           "generator and the site (the same wall for every thread count and run): a rough wall without the "
           "lattice's commensurability with the fluid. 0 <= j <= 0.3: two neighbours stay at least "
           "0.15 d apart (the worst case, across an fcc face diagonal at j = 0.3). The surface height is unchanged; "
           "not with wall_velocity = morris (its depths need sites on their layers)."},
          6, {GeneratorSpec{}.jitter}, PFSPH_AT(jitter),
          [](const double& j, const GeneratorSpec&) { return j >= 0.0 && j <= 0.3 ? "" : "must lie in [0, 0.3]"; }),
      entry<GeneratorSpec, double>(
          {"particles.film", "surface", "h", "model.md §8", "Height of the wall surface the film lies on."}, 2, {},
          PFSPH_AT(surface)),
      entry<GeneratorSpec, double>(
          {"particles.film", "thickness", "h", "model.md §8, §11",
           "Film thickness (0.3-0.5 h in the paper): with fill = layers the height of the slab whose lattice sites "
           "are filled (whole layers, 0.2336 h each on the default fcc lattice), with fill = volume the film's mean "
           "thickness (its volume at the rest density, N m / n0, over the area)."},
          4, {}, PFSPH_AT(thickness),
          [](const double& x, const GeneratorSpec&) { return x > 0.0 ? "" : "must be > 0"; }),
      entry<GeneratorSpec, std::string>({"particles.film", "fill", "-", "docs/reports/sliding-drops.md",
                                         "layers: every lattice site of the slab (whole layers); volume: whole layers "
                                         "up to the mean thickness and "
                                         "the fraction of the next layer's sites that makes it up, spread evenly (a "
                                         "2-d Kronecker sequence, the "
                                         "same for every seed), for a film of any thickness (a trailing film's "
                                         "0.14-0.24 h is below one layer)."},
                                        4, {GeneratorSpec{}.fill}, PFSPH_AT(fill),
                                        [](const std::string& f, const GeneratorSpec&) {
                                          return f == "layers" || f == "volume"
                                                     ? ""
                                                     : "expected 'layers' or 'volume', got '" + f + "'";
                                        }),
      lattice_key("particles.film", "fcc or sc."),
      spacing_key("particles.film"),
      xy_key("particles.film", "lo", "x-y lower corner.", &GeneratorSpec::lo, &model::Box::lo),
      xy_key("particles.film", "hi", "x-y upper corner.", &GeneratorSpec::hi, &model::Box::hi, xy_above_lo),
      entry<GeneratorSpec, std::string>(
          {"particles.csv", "file", "-", "-",
           "CSV with a header naming x, y, z and optionally kind (fluid/solid or 0/1), vx, vy, vz; path relative "
           "to the scene."},
          2, {}, PFSPH_AT(file)),
      entry_choice<GeneratorSpec>({"particles.csv", "kind", "-", "-", "Kind for rows without a kind column."}, 2,
                                  std::string(kind_name(GeneratorSpec{}.kind)), PFSPH_AT(kind), parse_kind, kind_name),
  };
  return rows;
}

}  // namespace detail

bool scene_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '+' || c == '-';
}

std::string scene_name_problem(const std::string& name) {
  // the name on one line, control characters as \xNN (io::one_line); appended, not "\"" + ... + "\"",
  // which gcc 12 reports as an overlapping memcpy (-Wrestrict, a false positive in char_traits.h)
  std::string shown(1, '"');
  shown += one_line(name);
  shown += '"';
  const std::string allowed =
      "a scene name names the run's folder (output/<name>): use letters, digits and . _ + - only, not starting "
      "with . or -";
  if (name.empty()) return "is empty; " + allowed;
  for (const char c : name)
    if (!scene_name_char(c)) {
      const auto u = static_cast<unsigned char>(c);
      std::ostringstream what;
      if (c == '/' || c == '\\')
        what << "'" << c << "' (a path separator)";
      else if (u < 0x20 || u == 0x7F)
        what << "a control character (byte 0x" << std::hex << static_cast<int>(u) << ")";
      else if (u >= 0x80)
        what << "a non-ASCII character";
      else
        what << "'" << c << "'";
      return shown + " holds " + what.str() + "; " + allowed;
    }
  if (name == "." || name == "..") return shown + " is not a folder name; " + allowed;
  if (name[0] == '.' || name[0] == '-') return shown + " starts with '" + name[0] + "'; " + allowed;
  return "";
}

const std::vector<KeyDoc>& scene_keys() {
  static const std::vector<KeyDoc> docs = [] {
    std::vector<KeyDoc> d;
    for (const auto& r : detail::key_rows()) d.push_back(r.doc);
    return d;
  }();
  return docs;
}

std::string scene_keys_markdown() {
  std::ostringstream s;
  s << "# Scene keys\n\n"
    << "Generated by `pfsph keys` from the table that also validates scene files (`io/scene_keys.cpp`); do not edit by "
       "hand.\n"
    << "A scene is a TOML file. Sections `[scene]`, `[domain]`, `[physics]`, `[eos]`, `[integrator]`, `[run]`,\n"
    << "`[settle]`, `[output]`; arrays of tables `[[schedule]]` and `[[particles]]` (whose keys depend on `type`).\n"
    << "An unknown key or section is an error. Units: h (kernel support), m (particle mass), t (model time),\n"
    << "see docs/units.md. `--set section.key=value` overrides a key (`particles.N.key` for the N-th generator).\n";
  std::string section;
  for (const auto& k : scene_keys()) {
    if (k.section != section) {
      section = k.section;
      s << "\n## `" << section << "`\n\n| key | type | unit | default | from | meaning |\n|---|---|---|---|---|---|\n";
    }
    s << "| `" << k.key << "` | " << k.type << " | " << k.unit << " | " << k.default_value << " | " << k.source << " | "
      << k.meaning << " |\n";
  }
  return s.str();
}

}  // namespace pfsph::io
