// Scene files: every class of error gets a message naming the file, the key and what was expected;
// generators produce the lattices model.md asks for; --set overrides; the key table is complete and
// docs/scene-keys.md is the generated one.
#define BOOST_TEST_MODULE scene
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "io/csv.hpp"
#include "io/scene.hpp"
#include "tests/helpers.hpp"

using namespace pfsph;
using namespace pfsph::io;

namespace {

const std::string kBase = R"(
[domain]
lo = [0, 0, -1.5]
hi = [4.67295, 4.67295, 6]
periodic = [true, true, false]

[physics]
effects = ["pressure", "viscosity", "cohesion", "adhesion"]
s_sf = 0.05

[run]
steps = 10

[[particles]]
type = "plate"
surface = 0.0

[[particles]]
type = "drop"
centre = [2.3, 2.3, 1.5]
radius = 1.2
)";

/// kBase with `from` replaced by `to` (which must occur).
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto pos = s.find(from);
  BOOST_REQUIRE_MESSAGE(pos != std::string::npos, "test bug: '" << from << "' not in the base scene");
  s.replace(pos, from.size(), to);
  return s;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Scene s = parse_scene(text, "bad.toml", sets);
    build_particles(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  std::string what, text;
  std::vector<std::string> expect;  // substrings of the message
};

}  // namespace

BOOST_AUTO_TEST_CASE(base_scene_is_valid) {
  Scene s = parse_scene(kBase, "base.toml");
  const ParticleSet p = build_particles(s);
  BOOST_TEST(p.count(Kind::fluid) > 100u);
  BOOST_TEST(p.count(Kind::solid) > 100u);
  BOOST_TEST(s.warnings.empty());
}

BOOST_AUTO_TEST_CASE(every_class_of_scene_error_is_named) {
  const std::vector<Case> cases = {
      {"syntax", kBase + "\n[physics\n", {"bad.toml", "not valid TOML"}},
      {"invalid UTF-8 in a literal string (toml11 3.7.1 read past its buffer on it: fuzz/crashers/scene)",
       edit("s_sf = 0.05", "s_sf = 0.05\ndescription = 'caf\xe9'"),
       {"bad.toml", "not valid TOML", "column", "UTF-8"}},
      {"particle limit", edit("radius = 1.2", "radius = 1e7"), {"particles.", "beyond the limit"}},
      {"unknown section", kBase + "\n[fluid]\nx = 1\n", {"bad.toml", "fluid", "unknown section"}},
      {"unknown key",
       edit("s_sf = 0.05", "s_sf = 0.05\nviscosty = 0.1"),
       {"physics.viscosty", "unknown key", "viscosity"}},
      {"wrong type", edit("s_sf = 0.05", "s_sf = \"strong\""), {"physics.s_sf", "expected a number", "a string"}},
      {"negative viscosity", edit("s_sf = 0.05", "viscosity = -0.1"), {"physics.viscosity", "must be >= 0", "line"}},
      {"unknown wall velocity",
       edit("s_sf = 0.05", "s_sf = 0.05\nwall_velocity = \"slip\""),
       {"physics.wall_velocity", "slip", "mirrored"}},
      {"missing domain", kBase.substr(kBase.find("[physics]")), {"domain", "required"}},
      {"missing effects",
       edit("effects = [\"pressure\", \"viscosity\", \"cohesion\", \"adhesion\"]", ""),
       {"physics.effects", "required"}},
      {"unknown effect",
       edit("\"adhesion\"]", "\"adhesion\", \"magnetism\"]"),
       {"physics.effects", "unknown effect 'magnetism'"}},
      {"effect twice", edit("\"adhesion\"]", "\"adhesion\", \"pressure\"]"), {"listed twice"}},
      {"unknown enum", edit("s_sf = 0.05", "kernel = \"gaussian\""), {"physics.kernel", "gaussian", "exact"}},
      {"noise without viscosity", edit("\"viscosity\", ", "\"noise\", "), {"physics.effects", "needs 'viscosity'"}},
      {"noise at zero viscosity",
       edit("\"adhesion\"]", "\"adhesion\", \"noise\"]\nviscosity = 0\nkT = 1e-6"),
       {"physics.viscosity", "needs a viscosity > 0"}},
      {"s_sf twice", edit("s_sf = 0.05", "s_sf = 0.05\ns_sf_ratio = 0.3"), {"s_sf_ratio", "not both"}},
      {"short periodic axis",
       edit("hi = [4.67295, 4.67295, 6]", "hi = [1.5, 4.67295, 6]"),
       {"domain", "periodic axis x", "at least 2h"}},
      {"hi below lo",
       edit("hi = [4.67295, 4.67295, 6]", "hi = [4.67295, 4.67295, -2]"),
       {"domain", "hi must exceed lo"}},
      {"array length", edit("lo = [0, 0, -1.5]", "lo = [0, 0]"), {"domain.lo", "array of 3 numbers"}},
      {"steps and end_time", edit("steps = 10", "steps = 10\nend_time = 5.0"), {"run", "exactly one"}},
      {"negative steps", edit("steps = 10", "steps = -10"), {"run.steps", ">= 0"}},
      {"integer expected", edit("steps = 10", "steps = 10.5"), {"run.steps", "expected an integer"}},
      {"lambda range", kBase + "\n[integrator]\nlambda = 2.0\n", {"integrator.lambda", "[0, 1]"}},
      {"dt positive", kBase + "\n[integrator]\ndt = 0\n", {"integrator.dt", "> 0"}},
      {"unknown generator",
       edit("type = \"drop\"", "type = \"cloud\""),
       {"particles.1.type", "unknown generator type 'cloud'"}},
      {"key of another generator",
       edit("radius = 1.2", "radius = 1.2\nthickness = 0.4"),
       {"particles.1.thickness", "unknown key"}},
      {"missing radius", edit("radius = 1.2", ""), {"particles.1.radius", "required"}},
      {"thin plate", edit("surface = 0.0", "surface = 0.0\nlayers = 2"), {"particles.0.layers", "at least 4 layers"}},
      {"empty film",
       kBase + "\n[[particles]]\ntype = \"film\"\nsurface = 0.0\nthickness = 0.01\n",
       {"particles.2", "no particles"}},
      {"no generators", kBase.substr(0, kBase.find("[[particles]]")), {"particles", "at least one"}},
      {"eos key of other law", kBase + "\n[eos]\nkind = \"linear\"\nb = 0.5\n", {"eos.b", "van_der_waals"}},
      {"ramp without to", kBase + "\n[[schedule]]\nparameter = \"g\"\nend = 100\n", {"schedule.0.to", "required"}},
      {"steps with end",
       kBase + "\n[[schedule]]\nparameter = \"alpha\"\nkind = \"steps\"\nevery = 10\nby = 1\nend = 5\n",
       {"schedule.0.end", "ramp"}},
      {"unknown schedule parameter",
       kBase + "\n[[schedule]]\nparameter = \"mu\"\nend = 10\nto = 1\n",
       {"schedule.0.parameter", "unknown scheduled parameter 'mu'"}},
      {"kolmogorov on a box open in z (its wavelength is L_z)",
       edit("\"adhesion\"]", "\"adhesion\", \"kolmogorov\"]\nkolmogorov_amplitude = 1e-4"),
       {"physics.effects", "'kolmogorov' needs periodic x and z"}},
      {"csv missing",
       kBase + "\n[[particles]]\ntype = \"csv\"\nfile = \"/nonexistent/p.csv\"\n",
       {"/nonexistent/p.csv", "cannot open"}},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.text);
    BOOST_TEST_CONTEXT(c.what << ": " << msg) {
      BOOST_TEST(!msg.empty());
      for (const auto& e : c.expect) BOOST_TEST(msg.find(e) != std::string::npos, "missing '" << e << "'");
    }
  }
}

BOOST_AUTO_TEST_CASE(set_overrides) {
  Scene s =
      parse_scene(kBase, "base.toml",
                  {"physics.viscosity=0.03", "particles.1.radius=1.5", "run.steps=7", "physics.kernel=literature"});
  BOOST_TEST(s.run.params.mu == 0.03);
  BOOST_TEST(s.generators[1].radius == 1.5);
  BOOST_TEST(s.run.steps == 7u);
  BOOST_TEST((s.run.params.kernel_constant == model::KernelConstant::literature));
  // rho0 follows an overridden s_ff (model.md §4)
  BOOST_TEST((parse_scene(kBase, "base.toml").run.params.wall_velocity == pfsph::model::WallVelocity::wall));
  BOOST_TEST((parse_scene(kBase, "base.toml", {"physics.wall_velocity=\"mirrored\""}).run.params.wall_velocity ==
              pfsph::model::WallVelocity::mirrored));
  Scene t = parse_scene(kBase, "base.toml", {"physics.s_ff=0.1"});
  BOOST_TEST(std::abs(t.run.params.eos.rho0 - (39.2 - 0.80527)) < 1e-3);
  BOOST_TEST(error_of(kBase, {"physics.visc=1"}).find("unknown key") != std::string::npos);
  BOOST_TEST(error_of(kBase, {"novalue"}).find("key=value") != std::string::npos);
  BOOST_TEST(error_of(kBase, {"particles.9.radius=1"}).find("not an index") != std::string::npos);
  BOOST_TEST(error_of(kBase, {"physics.viscosity=-1"}).find("must be >= 0") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(generators_follow_model_md) {
  Scene s = parse_scene(kBase, "base.toml");
  const ParticleSet p = build_particles(s);
  // fcc at n0 = 39.2: cube side (4/39.2)^(1/3) = 0.46730
  BOOST_TEST(std::abs(default_spacing(Lattice::fcc, 39.2, 1.0) - 0.4673) < 1e-4);
  BOOST_TEST(std::abs(default_spacing(Lattice::sc, 39.2, 1.0) - 0.2944) < 1e-4);
  // drop: N ~ (4/3) pi R^3 n within the lattice's surface roughness (~ 4 pi R^2 n a/2 sites)
  const double R = 1.2, n = 39.2, a = 0.46729;
  const double expect = 4.0 / 3.0 * std::numbers::pi * R * R * R * n;
  const double rough = 4.0 * std::numbers::pi * R * R * n * a / 2.0;
  BOOST_TEST(std::abs(static_cast<double>(p.count(Kind::fluid)) - expect) < rough);
  // plate: 5 fcc layers (>= 4 and >= h), surface a/4 above the top layer's centres
  BOOST_TEST(s.generators[0].layers == 5);
  double ztop = -1e9, zbot = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.is_fluid(i)) {
      ztop = std::max(ztop, p.x[i][2]);
      zbot = std::min(zbot, p.x[i][2]);
    }
  BOOST_TEST(std::abs(ztop - (-a / 4.0)) < 1e-4);
  BOOST_TEST(std::abs((ztop - zbot) - 4.0 * a / 2.0) < 1e-4);
  BOOST_TEST(s.run.walls.size() == 1u);
  BOOST_TEST(std::abs(s.run.walls[0].z_hi - ztop) < 1e-9);
  // the plate tiles the periodic x-y box: 10 x 10 cells x 2 sites per layer x 5 layers
  BOOST_TEST(p.count(Kind::solid) == 10u * 10u * 2u * 5u);
}

BOOST_AUTO_TEST_CASE(kolmogorov_amplitude_without_its_effect_is_a_warning) {
  Scene s = parse_scene(edit("s_sf = 0.05", "s_sf = 0.05\nkolmogorov_amplitude = 1e-4"), "k.toml");
  BOOST_TEST(s.warnings.size() == 1u);
  BOOST_TEST(s.warnings[0].find("kolmogorov_amplitude is set but the effect 'kolmogorov' is not enabled") !=
             std::string::npos);
}

BOOST_AUTO_TEST_CASE(seam_warning_on_incommensurate_periodic_lattice) {
  Scene s = parse_scene(edit("hi = [4.67295, 4.67295, 6]", "hi = [4.5, 4.67295, 6]"), "seam.toml");
  build_particles(s);
  BOOST_TEST(s.warnings.size() == 1u);
  BOOST_TEST(s.warnings[0].find("seam") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(csv_particles_round_trip_and_errors) {
  ParticleSet p;
  p.add(Kind::fluid, Vec3(0.1, 0.2, 0.3), Vec3(1, 2, 3));
  p.add(Kind::solid, Vec3(1.0 / 3.0, 0.5, 0.7));
  std::ostringstream out;
  write_particles_csv(out, p, "provenance line");
  std::istringstream in(out.str());
  const auto rows = parse_particles_csv(in, "state.csv");
  BOOST_TEST(rows.size() == 2u);
  BOOST_TEST((rows[0].x == p.x[0]));  // 17 significant digits: exact
  BOOST_TEST((rows[0].v == p.v[0]));
  BOOST_TEST((rows[1].x == p.x[1]));
  BOOST_TEST((rows[1].kind == Kind::solid));
  auto err = [](const std::string& text) {
    std::istringstream s(text);
    try {
      parse_particles_csv(s, "p.csv");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BOOST_TEST(err("x,y\n1,2\n").find("no column 'z'") != std::string::npos);
  BOOST_TEST(err("x,y,z\n1,2\n").find("p.csv:2") != std::string::npos);
  BOOST_TEST(err("x,y,z\n1,2,abc\n").find("'abc' is not a finite number") != std::string::npos);
  BOOST_TEST(err("x,y,z\n1,2,nan\n").find("not a finite number") != std::string::npos);
  BOOST_TEST(err("x,y,z,kind\n1,2,3,gas\n").find("column 'kind'") != std::string::npos);
  BOOST_TEST(err("x,x,z\n").find("twice") != std::string::npos);
  BOOST_TEST(err("# only comments\n").find("no header") != std::string::npos);
  BOOST_TEST(err("x,y,z\n").find("no particle rows") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(key_table_drives_validation) {
  // Every documented key is read by the parser: giving it a value of the wrong type is an error
  // that names it (a key listed but ignored would pass silently).
  for (const auto& k : scene_keys()) {
    if (k.section.rfind("particles", 0) == 0 || k.section == "schedule") continue;  // covered by the cases above
    if (k.section == "physics" && k.key == "effects") continue;                     // required list, tested above
    const std::string bad = k.type.find("string") != std::string::npos ? "{ x = 1 }" : "\"wrong\"";
    const std::string msg = error_of(kBase, {k.section + "." + k.key + "=" + bad});
    BOOST_TEST_CONTEXT(k.section << "." << k.key << ": " << msg) {
      BOOST_TEST(msg.find(k.section + "." + k.key) != std::string::npos);
    }
  }
}

BOOST_AUTO_TEST_CASE(key_table_drives_entries) {
  // The same for the keys of [[particles]] and [[schedule]] entries: each is read by the entry reader
  // from its row (a row the reader skipped would pass silently), on an entry that is valid otherwise.
  const std::map<std::string, std::string> entry = {
      {"particles", "{ type = \"drop\", centre = [2.3, 2.3, 1.5], radius = 1.2 }"},
      {"particles.block", "{ type = \"block\", lo = [1, 1, 1], hi = [2, 2, 2] }"},
      {"particles.drop", "{ type = \"drop\", centre = [2.3, 2.3, 1.5], radius = 1.2 }"},
      {"particles.plate", "{ type = \"plate\", surface = 0.0 }"},
      {"particles.film", "{ type = \"film\", surface = 0.0, thickness = 0.4 }"},
      {"particles.csv", "{ type = \"csv\", file = \"absent.csv\" }"}};
  const std::vector<std::string> schedules = {
      "\n[[schedule]]\nparameter = \"alpha\"\nkind = \"ramp\"\nend = 10\nto = 5\n",
      "\n[[schedule]]\nparameter = \"alpha\"\nkind = \"steps\"\nevery = 1\nby = 1\n"};
  std::size_t checked = 0;
  for (const auto& k : scene_keys()) {
    const bool generator = k.section.rfind("particles", 0) == 0;
    if (!generator && k.section != "schedule") continue;
    const std::string bad = k.type.find("string") != std::string::npos ? "{ x = 1 }" : "\"wrong\"";
    const std::string key = (generator ? "particles.0." : "schedule.0.") + k.key;
    std::vector<std::string> msgs;
    if (generator) {
      BOOST_REQUIRE_MESSAGE(entry.count(k.section), "test bug: no valid entry for " << k.section);
      msgs.push_back(error_of(kBase, {"particles.0=" + entry.at(k.section), key + "=" + bad}));
    } else {  // a key of one schedule kind: named by the error of at least the entry of that kind
      for (const auto& sc : schedules) msgs.push_back(error_of(kBase + sc, {key + "=" + bad}));
    }
    const bool named = std::any_of(msgs.begin(), msgs.end(),
                                   [&](const std::string& m) { return m.find(key + ": ") != std::string::npos; });
    BOOST_TEST_CONTEXT(k.section << "." << k.key << ": " << msgs.front()) { BOOST_TEST(named); }
    ++checked;
  }
  BOOST_TEST(checked > 30u);
}

BOOST_AUTO_TEST_CASE(generated_key_reference_is_current) {
  std::ifstream in(test::source_path("docs/scene-keys.md"));
  std::stringstream doc;
  doc << in.rdbuf();
  BOOST_TEST(doc.str() == scene_keys_markdown(),
             "docs/scene-keys.md is stale: regenerate with `pfsph keys > docs/scene-keys.md`");
}
