// Scene files: every class of error gets a message naming the file, the key and what was expected;
// generators produce the lattices model.md asks for; --set overrides; the key table is complete and
// docs/scene-keys.md is the generated one.
#define BOOST_TEST_MODULE scene
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "io/csv.hpp"
#include "io/scene.hpp"
#include "runs/run.hpp"
#include "sliding/sweep.hpp"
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
      {"cap angle of 180",
       kBase + "\n[[particles]]\ntype = \"cap\"\nsurface = 0.0\nradius = 1\nangle = 180\n",
       {"particles.2.angle", "strictly between 0 and 180"}},
      {"cap without angle",
       kBase + "\n[[particles]]\ntype = \"cap\"\nsurface = 0.0\nradius = 1\n",
       {"particles.2.angle", "required"}},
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
  BOOST_TEST((parse_scene(kBase, "base.toml", {"physics.wall_velocity=\"morris\""}).run.params.wall_velocity ==
              pfsph::model::WallVelocity::morris));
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

BOOST_AUTO_TEST_CASE(a_cap_has_its_volume_angle_and_the_plates_lattice) {
  // A cap of the volume of a sphere of radius R at angle theta on the plate's surface: N ~ V n within the
  // lattice's roughness over its surface; its first layer half a layer above the surface; its top within a
  // layer below H = rc (1 - cos theta); its base radius within a spacing of rc sin theta (theta < 90) or its
  // widest radius within one of rc; and its lattice continues the plate's (no fluid site nearer a solid site
  // than the fcc nearest-neighbour distance a/sqrt 2: a cap cut from a shifted lattice would have some).
  const double a = 0.4672951871697985, n = 39.2, R = 2.0, L = 25 * a;
  for (const double theta : {30.0, 60.0, 90.0, 120.0}) {
    std::ostringstream t;
    t << std::setprecision(17) << "[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
      << ", 8]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
      << "[[particles]]\ntype = \"plate\"\nsurface = 0.0\n[[particles]]\ntype = \"cap\"\nsurface = 0.0\n"
      << "radius = " << R << "\nangle = " << theta << "\n";
    Scene s = parse_scene(t.str(), "cap.toml");
    const ParticleSet p = build_particles(s);
    BOOST_TEST_CONTEXT("theta = " << theta) {
      const double th = theta * std::numbers::pi / 180.0, c = std::cos(th);
      const double rc = R * std::cbrt(4.0 / (2.0 - 3.0 * c + c * c * c)), H = rc * (1.0 - c);
      const double area = 2.0 * std::numbers::pi * rc * H + std::numbers::pi * std::pow(rc * std::sin(th), 2);
      const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R;
      BOOST_TEST(std::abs(static_cast<double>(p.count(Kind::fluid)) - V * n) < area * n * a / 2.0);
      double zmin = 1e9, zmax = -1e9, rbase = 0.0, rwide = 0.0, nearest = 1e9;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.is_fluid(i)) continue;
        const double z = p.x[i][2], r = std::hypot(p.x[i][0] - L / 2, p.x[i][1] - L / 2);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
        rwide = std::max(rwide, r);
        if (z < a / 2) rbase = std::max(rbase, r);
        for (std::size_t j = 0; j < p.size(); ++j)
          if (!p.is_fluid(j)) nearest = std::min(nearest, s.run.box.displacement(p.x[i], p.x[j]).norm());
      }
      BOOST_TEST(std::abs(zmin - a / 4.0) < 1e-9);
      BOOST_TEST(zmax < H);
      BOOST_TEST(zmax > H - a / 2.0);
      if (theta < 90.0)
        BOOST_TEST(std::abs(rbase - rc * std::sin(th)) < a);
      else
        BOOST_TEST(std::abs(rwide - rc) < a);
      BOOST_TEST(nearest > a / std::sqrt(2.0) - 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_volume_film_has_its_mean_thickness_spread_evenly) {
  // fill = "volume": N m / (n0 A) (m = 1) equals the mean thickness t to within half a site (the partial layer keeps
  // round(part x its sites)); whole layers below it, every site on the plate's lattice (half-layer heights);
  // the partial layer's sites spread evenly: in every patch of 2 a x 2 a (8 sites of a whole layer) the
  // count stays within 2 sites of 8 part (seen: within 1.6), where a random choice of the same fraction has
  // a standard deviation of 1.1-1.4 sites a patch (binomial) and strays further over 144 patches.
  // fill = "layers" keeps whole layers (the slab's sites). count_particles agrees with build_particles.
  const double a = 0.4672951871697985, n0 = 39.2, d = a / 2.0, L = 24 * a;
  for (const double t : {0.1, 0.19, 0.2336475935848993, 0.3, 0.5}) {
    std::ostringstream s;
    s << std::setprecision(17) << "[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
      << ", 4]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
      << "[[particles]]\ntype = \"plate\"\nsurface = 0.0\n[[particles]]\ntype = \"film\"\nsurface = 0.0\n"
      << "fill = \"volume\"\nthickness = " << t << "\n";
    Scene sc = parse_scene(s.str(), "film.toml");
    const auto counted = count_particles(sc);
    const ParticleSet p = build_particles(sc);
    BOOST_TEST_CONTEXT("t = " << t) {
      BOOST_TEST(counted.at(1) == p.count(Kind::fluid));
      const double area = L * L, mean = static_cast<double>(p.count(Kind::fluid)) / (n0 * area);
      BOOST_TEST(std::abs(mean - t) <= 0.5 / (n0 * area) + 1e-12);
      const int full = static_cast<int>(std::floor(t / d + 1e-9));
      const double part = t / d - full;
      const int cells = 12;  // patches of 2 a (0.93 h): a whole layer puts exactly 8 sites in each
      const double patch = L / cells;
      std::vector<int> in_patch(cells * cells, 0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.is_fluid(i)) continue;
        const double k = p.x[i][2] / d - 0.5;  // layer index: a whole number
        BOOST_TEST(std::abs(k - std::round(k)) < 1e-9);
        BOOST_TEST(std::round(k) <= full);
        if (std::round(k) == full)
          ++in_patch[static_cast<int>(p.x[i][0] / patch) * cells + static_cast<int>(p.x[i][1] / patch)];
      }
      if (part > 1e-9) {
        const double expect = part * 2.0 / (a * a) * patch * patch;  // fcc (100): 2 sites per a^2
        int worst = 0;
        for (const int c : in_patch) worst = std::max(worst, static_cast<int>(std::abs(c - expect) + 0.5));
        BOOST_TEST(worst <= 2);
      }
    }
  }
  // the slab mode: thickness 0.19 fills the one whole layer below it (0.2336 h of volume)
  std::ostringstream s;
  s << std::setprecision(17) << "[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
    << ", 4]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
    << "[[particles]]\ntype = \"plate\"\nsurface = 0.0\n[[particles]]\ntype = \"film\"\nsurface = 0.0\n"
    << "thickness = 0.19\n";
  Scene sc = parse_scene(s.str(), "film.toml");
  const ParticleSet p = build_particles(sc);
  BOOST_TEST(static_cast<double>(p.count(Kind::fluid)) == 2.0 / (a * a) * L * L, boost::test_tools::tolerance(1e-9));
  // an unknown fill is refused by name
  try {
    parse_scene(s.str() + "fill = \"half\"\n", "film.toml");
    BOOST_TEST(false, "fill = half accepted");
  } catch (const SceneError& e) {
    BOOST_TEST(std::string(e.what()).find("fill") != std::string::npos, e.what());
    BOOST_TEST(std::string(e.what()).find("'layers' or 'volume'") != std::string::npos, e.what());
  }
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
      {"particles.cap", "{ type = \"cap\", surface = 0.0, radius = 1.2, angle = 60 }"},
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

// ---------------------------------------------------------------------------------------------
// Issue 19: limits on every input.

namespace {
/// The first line of a message (messages are one line; a test failure shows the rest).
bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace

BOOST_AUTO_TEST_CASE(numbers_beyond_their_type_are_refused_not_saturated) {
  // toml11 3.7.1 saturates an integer beyond int64 to INT64_MAX and a float beyond double to DBL_MAX
  // (while `inf` is refused): the literal is read again and refused, naming file, key, line and literal
  const std::vector<Case> cases = {
      {"integer beyond int64",
       edit("steps = 10", "steps = 99999999999999999999"),
       {"bad.toml: run.steps: integer 99999999999999999999 is beyond the 64-bit range", "line 12",
        "`steps = 99999999999999999999`"}},
      {"integer just beyond int64",
       edit("steps = 10", "steps = 9223372036854775808"),
       {"run.steps: integer 9223372036854775808 is beyond the 64-bit range"}},
      {"negative integer beyond int64",
       kBase + "\n[scene]\nseed = -9223372036854775809\n",
       {"scene.seed: integer -9223372036854775809 is beyond the 64-bit range"}},
      {"hexadecimal beyond int64",
       edit("steps = 10", "steps = 0x1_0000_0000_0000_0000"),
       {"run.steps: integer 0x1_0000_0000_0000_0000 is beyond the 64-bit range"}},
      {"float beyond double",
       edit("s_sf = 0.05", "s_sf = 0.05\nviscosity = 1e400"),
       {"bad.toml: physics.viscosity: 1e400 is beyond the range of a double", "line 10"}},
      {"float below the smallest double",
       edit("s_sf = 0.05", "s_sf = 0.05\nviscosity = 1e-400"),
       {"bad.toml: physics.viscosity: 1e-400 is nearer 0 than the smallest positive double", "line 10"}},
      {"negative float below the smallest double in an array",
       edit("lo = [0, 0, -1.5]", "lo = [0, 0, -2.5e-999]"),
       {"domain.lo: -2.5e-999 is nearer 0 than the smallest positive double"}},
      {"negative float beyond double in an array",
       edit("lo = [0, 0, -1.5]", "lo = [0, 0, -1.5e999]"),
       {"domain.lo: -1.5e999 is beyond the range of a double"}},
      {"float beyond double in a generator",
       edit("radius = 1.2", "radius = 2e308"),
       {"particles.1.radius: 2e308 is beyond the range of a double"}},
      {"negative count", edit("steps = 10", "steps = -10"), {"run.steps", "must be >= 0", "[0, 9223372036854775807]"}},
      {"negative seed", kBase + "\n[scene]\nseed = -1\n", {"scene.seed", "must lie in [0, 9223372036854775807]"}},
      {"layers beyond an int",
       edit("surface = 0.0", "surface = 0.0\nlayers = 4294967297"),
       {"particles.0.layers", "must lie in [4, 1000000]"}},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.text);
    BOOST_TEST_CONTEXT(c.what << ": " << msg) {
      BOOST_TEST(!msg.empty());
      for (const auto& e : c.expect) BOOST_TEST(msg.find(e) != std::string::npos, "missing '" << e << "'");
    }
  }
  // the largest and smallest values of each type are accepted
  BOOST_TEST(parse_scene(edit("steps = 10", "steps = 9223372036854775807"), "ok.toml").run.steps ==
             9223372036854775807u);
  BOOST_TEST(parse_scene(kBase + "\n[scene]\nseed = 0x7FFF_FFFF_FFFF_FFFF\n", "ok.toml").run.seed ==
             9223372036854775807u);
  BOOST_TEST(
      parse_scene(edit("s_sf = 0.05", "s_sf = 0.05\nviscosity = 1.7976931348623157e308"), "ok.toml").run.params.mu ==
      std::numeric_limits<double>::max());
  BOOST_TEST(parse_scene(edit("s_sf = 0.05", "s_sf = 0.05\nviscosity = 5e-324"), "ok.toml").run.params.mu ==
             std::numeric_limits<double>::denorm_min());
  BOOST_TEST(parse_scene(edit("s_sf = 0.05", "s_sf = 0.05\nviscosity = 0.0e-400"), "ok.toml").run.params.mu == 0.0);
  // the same through --set
  const std::string big = error_of(kBase, {"run.steps=99999999999999999999"});
  BOOST_TEST(starts_with(big,
                         "--set run.steps=99999999999999999999: run.steps: integer 99999999999999999999 is "
                         "beyond the 64-bit range"),
             big);
  const std::string huge = error_of(kBase, {"physics.viscosity=1e400"});
  BOOST_TEST(starts_with(huge,
                         "--set physics.viscosity=1e400: physics.viscosity: 1e400 is beyond the range of a "
                         "double"),
             huge);
  const std::string arr = error_of(kBase, {"domain.hi=[4.67295, 4.67295, 1e999]"});
  BOOST_TEST(arr.find("1e999 is beyond the range of a double") != std::string::npos, arr);
}

BOOST_AUTO_TEST_CASE(set_errors_name_the_set_argument) {
  // a bad --set value was blamed on "line 1" of the scene file: the message now starts with the argument
  const std::map<std::string, std::string> cases = {
      {"physics.viscosity=-1", "must be >= 0"},
      {"run.steps=abc", "expected an integer, got a string"},
      {"run.steps=1.5", "expected an integer, got a number"},
      {"physics.effects=3", "expected an array of strings"},
      {"physics.kernel=\"gaussian\"", "gaussian"},
      {"particles.1.radius=-2", "must be > 0"},
      {"physics.visc=1", "unknown key"},
      {"scene.name=a/b", "path separator"},
  };
  for (const auto& [set, why] : cases) {
    const std::string msg = error_of(kBase, {set});
    BOOST_TEST_CONTEXT(set << ": " << msg) {
      BOOST_TEST(starts_with(msg, "--set " + set + ": " + set.substr(0, set.find('=')) + ": "));
      BOOST_TEST(msg.find(why) != std::string::npos);
      BOOST_TEST(msg.find("line 1") == std::string::npos);
      BOOST_TEST(msg.find("bad.toml") == std::string::npos);
    }
  }
  // a value from the file keeps its file and line, also when other values come from --set
  const std::string file = error_of(edit("steps = 10", "steps = -3"), {"physics.viscosity=0.2"});
  BOOST_TEST(starts_with(file, "bad.toml: run.steps: "), file);
  BOOST_TEST(file.find("(line 12: `steps = -3`)") != std::string::npos, file);
}

BOOST_AUTO_TEST_CASE(a_directory_is_not_a_scene_file) {
  const auto dir = std::filesystem::temp_directory_path() / "pfsph_test_scene_dir.toml";
  std::filesystem::create_directories(dir);
  std::string msg;
  try {
    load_scene(dir);
  } catch (const SceneError& e) {
    msg = e.what();
  }
  BOOST_TEST(msg == dir.string() + ": is a directory, not a scene file");
  std::filesystem::remove(dir);
  // and a CSV generator naming a directory
  const std::string csv = error_of(kBase + "\n[[particles]]\ntype = \"csv\"\nfile = \"/tmp\"\n");
  BOOST_TEST(csv == "/tmp: is a directory, not a particle CSV file", csv);
}

BOOST_AUTO_TEST_CASE(scene_names_stay_inside_the_output_folder) {
  // `pfsph run` writes to output/<name>: a name is one plain folder name
  for (const std::string bad : {"", ".", "..", "../up", "/abs", "a/b", "a\\\\b", ".hidden", "-rf", "sp ace", "tab\\t",
                                "nul\\u0000", "caf\\u00e9", "a:b", "new\\nline"}) {
    const std::string msg = error_of(kBase + "\n[scene]\nname = \"" + bad + "\"\n");
    BOOST_TEST_CONTEXT("name \"" << bad << "\": " << msg) {
      BOOST_TEST(msg.find("bad.toml: scene.name: ") == 0u);
      BOOST_TEST(msg.find("use letters, digits and . _ + - only, not starting with . or -") != std::string::npos);
      BOOST_TEST(msg.find('\n') == std::string::npos);  // one line, control characters shown escaped
    }
  }
  for (const std::string good : {"demo", "R2.5-alpha_45+x", "a..b", "0", "x-"})
    BOOST_TEST(parse_scene(kBase + "\n[scene]\nname = \"" + good + "\"\n", "ok.toml").name == good);
  // the default, from the file name, keeps only the allowed characters
  BOOST_TEST(parse_scene(kBase, "dir/my scene.toml").name == "my_scene");
  BOOST_TEST(parse_scene(kBase, "dir/.hidden.toml").name == "_hidden");
  BOOST_TEST(parse_scene(kBase, "dir/-x.toml").name == "_x");
  BOOST_TEST(parse_scene(kBase, "young-laplace drop R=3").name == "young-laplace_drop_R_3");
  // every scene the project ships or tests with is a valid name (and so is every sweep's base)
  std::size_t n = 0;
  for (const char* dir : {"scenes", "tests/data", "sweeps/base"})
    for (const auto& e : std::filesystem::directory_iterator(test::source_path(dir))) {
      if (e.path().extension() != ".toml") continue;
      BOOST_TEST_CONTEXT(e.path()) {
        const Scene s = load_scene(e.path());
        BOOST_TEST(scene_name_problem(s.name) == "");
      }
      ++n;
    }
  BOOST_TEST(n > 10u);
}

namespace {
/// The warnings of a scene, after its particles are built (the adhesion warning needs them).
std::vector<std::string> warnings_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  Scene s = parse_scene(text, "w.toml", sets);
  build_particles(s);
  return s.warnings;
}
std::string joined(const std::vector<std::string>& w) {
  std::string out;
  for (const auto& x : w) out += x + "\n";
  return out;
}
}  // namespace

BOOST_AUTO_TEST_CASE(parameters_without_their_effect_are_warnings) {
  // kBase lists pressure, viscosity, cohesion and adhesion (with a plate): set a parameter of another effect
  struct W {
    std::string what, text;
    std::vector<std::string> sets, expect;
  };
  const std::string no_adhesion =
      edit("effects = [\"pressure\", \"viscosity\", \"cohesion\", \"adhesion\"]\ns_sf = 0.05",
           "effects = [\"pressure\", \"viscosity\", \"cohesion\"]");
  const std::vector<W> cases = {
      {"gravity",
       edit("s_sf = 0.05", "s_sf = 0.05\ngravity = 1e-3"),
       {},
       {"physics.gravity is set but the effect 'gravity' is not enabled (physics.effects): it has no effect"}},
      {"gravity and alpha, one warning",
       edit("s_sf = 0.05", "s_sf = 0.05\ngravity = 1e-3\nalpha = 30"),
       {},
       {"physics.gravity and physics.alpha are set but the effect 'gravity' is not enabled", "they have no effect"}},
      {"gravity by --set", kBase, {"physics.gravity=1e-3"}, {"physics.gravity is set but the effect 'gravity'"}},
      {"kT", edit("s_sf = 0.05", "s_sf = 0.05\nkT = 1e-5"), {}, {"physics.kT is set but the effect 'noise'"}},
      {"noise keys",
       edit("s_sf = 0.05", "s_sf = 0.05\nnoise = \"paper\"\nnoise_distribution = \"uniform\""),
       {},
       {"physics.noise and physics.noise_distribution are set but the effect 'noise'"}},
      {"s_sf without adhesion",
       edit("effects = [\"pressure\", \"viscosity\", \"cohesion\", \"adhesion\"]",
            "effects = [\"pressure\", \"viscosity\", \"cohesion\"]"),
       {},
       {"physics.s_sf is set but the effect 'adhesion' is not enabled"}},
      {"s_sf_ratio without adhesion", no_adhesion, {"physics.s_sf_ratio=0.5"}, {"physics.s_sf_ratio is set"}},
      {"viscosity without its effect",
       edit("effects = [\"pressure\", \"viscosity\", \"cohesion\", \"adhesion\"]",
            "effects = [\"pressure\", \"cohesion\", \"adhesion\"]\nviscosity = 0.2"),
       {},
       {"physics.viscosity is set but the effect 'viscosity' is not enabled"}},
      {"kolmogorov_amplitude",
       edit("s_sf = 0.05", "s_sf = 0.05\nkolmogorov_amplitude = 1e-4"),
       {},
       {"physics.kolmogorov_amplitude is set but the effect 'kolmogorov' is not enabled"}},
      {"a schedule of g without gravity",
       kBase + "\n[[schedule]]\nparameter = \"g\"\nend = 100\nto = 1e-3\n",
       {},
       {"schedule.0 (parameter g) is set but the effect 'gravity' is not enabled"}},
      {"a schedule of kT without noise",
       kBase + "\n[[schedule]]\nparameter = \"kT\"\nend = 100\nto = 1e-5\n",
       {},
       {"schedule.0 (parameter kT) is set but the effect 'noise'"}},
      {"adhesion without solid particles",
       kBase.substr(0, kBase.find("[[particles]]")) + "[[particles]]\ntype = \"drop\"\ncentre = [2.3, 2.3, 1.5]\n"
                                                      "radius = 1.2\n",
       {},
       {"the effect 'adhesion' is enabled but the scene has no solid particles"}},
  };
  for (const auto& c : cases) {
    const auto w = warnings_of(c.text, c.sets);
    BOOST_TEST_CONTEXT(c.what << ":\n" << joined(w)) {
      BOOST_TEST(w.size() == 1u);
      for (const auto& e : c.expect) BOOST_TEST(joined(w).find(e) != std::string::npos, "missing '" << e << "'");
    }
  }
  // the same parameters with their effects, or left at their defaults, warn about nothing
  BOOST_TEST(warnings_of(kBase).empty());
  BOOST_TEST(warnings_of(no_adhesion).empty());  // s_sf's default is not "set"
  BOOST_TEST(warnings_of(edit("\"adhesion\"]\ns_sf = 0.05",
                              "\"adhesion\", \"gravity\", \"noise\"]\ns_sf = 0.05\n"
                              "gravity = 1e-3\nalpha = 30\nkT = 1e-6\nnoise = \"paper\""))
                 .empty());
}

BOOST_AUTO_TEST_CASE(shipped_scenes_and_sweep_runs_are_warning_free) {
  // scenes/*.toml (pfsph check, tests/test_cli.cpp checks the program's output too) and every run of every
  // shipped sweep (its base scene with the run's --set values), before and after their particles are made
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("scenes"))) {
    if (e.path().extension() != ".toml") continue;
    Scene s = load_scene(e.path());
    build_particles(s);
    BOOST_TEST(s.warnings.empty(), e.path().filename().string() << ":\n" << joined(s.warnings));
    ++n;
  }
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("sweeps"))) {
    if (e.path().extension() != ".toml") continue;
    for (const auto& r : sliding::load_sweep(e.path()).runs) {
      const Scene s = load_scene(r.base, r.overrides);
      BOOST_TEST(s.warnings.empty(), e.path().filename().string() << " " << r.id << ":\n" << joined(s.warnings));
      ++n;
    }
  }
  BOOST_TEST(n > 20u);
}

BOOST_AUTO_TEST_CASE(effective_parameters_are_zero_without_their_effect) {
  // series.csv reports what the forces apply: g without gravity, kT without noise, s_sf without adhesion or
  // without solids are 0 (the configured values stay available as g(), kT(), s_sf())
  auto sim = [](const std::string& text) {
    return runs::open(parse_scene(text, "e.toml"), {BackendKind::reference, 1});
  };
  const std::string params = "s_sf = 0.05\ngravity = 1e-3\nkT = 1e-6\n";
  runs::Run off = sim(edit("\"adhesion\"]\ns_sf = 0.05", "\"adhesion\"]\n" + params));  // no gravity, no noise
  BOOST_TEST(off.sim->g() == 1e-3);
  BOOST_TEST(off.sim->effective_g() == 0.0);
  BOOST_TEST(off.sim->kT() == 1e-6);
  BOOST_TEST(off.sim->effective_kT() == 0.0);
  BOOST_TEST(off.sim->effective_s_sf() == 0.05);  // adhesion with a plate
  runs::Run on = sim(edit("\"adhesion\"]\ns_sf = 0.05", "\"adhesion\", \"gravity\", \"noise\"]\n" + params));
  BOOST_TEST(on.sim->effective_g() == 1e-3);
  BOOST_TEST(on.sim->effective_kT() == 1e-6);
  const std::string no_solid = kBase.substr(0, kBase.find("[[particles]]")) +
                               "[[particles]]\ntype = \"drop\"\ncentre = [2.3, 2.3, 1.5]\n"
                               "radius = 1.2\n";
  runs::Run dry = sim(no_solid);
  BOOST_TEST(dry.sim->s_sf() == 0.05);
  BOOST_TEST(dry.sim->effective_s_sf() == 0.0);
}

BOOST_AUTO_TEST_CASE(particle_counts_agree_with_build_particles) {
  // count_particles runs the generators without storing: it must agree exactly with build_particles, on
  // every shipped scene, every test scene and generators cut at awkward extents
  std::vector<Scene> scenes;
  for (const char* dir : {"scenes", "tests/data", "sweeps/base"})
    for (const auto& e : std::filesystem::directory_iterator(test::source_path(dir)))
      if (e.path().extension() == ".toml") scenes.push_back(load_scene(e.path()));
  scenes.push_back(parse_scene(kBase, "base.toml"));
  for (const double x : {0.3, 1.0, 1.1682379679, 2.336475935, 3.7})  // extents on and off lattice planes
    scenes.push_back(parse_scene(kBase + "\n[[particles]]\ntype = \"block\"\nlo = [0.1, 0.2, 2.9]\nhi = [" +
                                     std::to_string(x + 0.1) + ", 4.5, " + std::to_string(2.9 + x) +
                                     "]\nlattice = \"sc\"\n\n[[particles]]\ntype = \"film\"\nsurface = 0.0\n"
                                     "thickness = " +
                                     std::to_string(x) + "\n",
                                 "cut.toml"));
  for (auto& s : scenes) {
    const auto counted = count_particles(s);
    const ParticleSet p = build_particles(s);
    BOOST_TEST_CONTEXT(s.file.string()) {
      BOOST_TEST(counted == s.generated, boost::test_tools::per_element());
      BOOST_TEST(estimate_run(s, BackendKind::optimized).particles == p.size());
    }
  }
  BOOST_TEST(scenes.size() > 15u);
}

BOOST_AUTO_TEST_CASE(a_scene_beyond_the_machines_memory_is_refused_up_front) {
  // 1.6e8 particles (a 340^3-cell fcc block): was 20 s of silence and a bare std::bad_alloc; now counted
  // and refused before any particle is allocated, with the figures
  const double L = 340 * 0.4672951871697985;
  std::ostringstream t;
  t << std::setprecision(17) << "[scene]\nname = \"huge\"\n[domain]\nlo = [0, 0, 0]\nhi = [" << L << ", " << L << ", "
    << L << "]\nperiodic = [true, true, true]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
    << "[[particles]]\ntype = \"block\"\nlo = [0, 0, 0]\nhi = [" << L << ", " << L << ", " << L << "]\n";
  const auto start = std::chrono::steady_clock::now();
  const Scene s = parse_scene(t.str(), "huge.toml");
  const RunEstimate e = estimate_run(s, BackendKind::optimized);
  std::string msg;
  try {
    check_memory(s, e, BackendKind::optimized, 16ull << 30);  // a 16 GiB machine
  } catch (const SceneError& x) {
    msg = x.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  BOOST_TEST(e.particles == 4u * 340u * 340u * 340u);
  BOOST_TEST(seconds < 0.5);
  BOOST_TEST(msg ==
             "scene huge would make 157216000 particles needing about 300 GiB (estimate, optimized backend), more "
             "than this machine's 16 GiB of memory");
  // the machine's own memory is known here, and this machine cannot hold the scene either
  BOOST_TEST(physical_memory() > (256ull << 20));
  BOOST_CHECK_THROW(check_memory(s, e, BackendKind::optimized), SceneError);
  // the shipped scenes fit easily; unknown memory (0) checks nothing
  BOOST_CHECK_NO_THROW(check_memory(s, e, BackendKind::optimized, 0));
  Scene demo = load_scene(test::source_path("scenes/demo.toml"));
  BOOST_CHECK_NO_THROW(check_memory(demo, estimate_run(demo, BackendKind::reference), BackendKind::reference));
}

BOOST_AUTO_TEST_CASE(memory_estimate_covers_the_measured_peaks) {
  // the measured peaks (io/generators.cpp, above memory_bytes): the estimate is above each, at most ~2x
  struct M {
    BackendKind b;
    std::size_t n;
    double bytes;
  };
  const double base = 8.5e6;  // the 500-particle run
  for (const M m : {M{BackendKind::optimized, 97556, base + 97056 * 1448.0},
                    M{BackendKind::optimized, 1000188, base + 999688 * 1378.0},
                    M{BackendKind::reference, 31500, base + 31000 * 639.0}}) {
    const double est = memory_bytes(m.n, m.b, 39.2);
    BOOST_TEST(est > m.bytes);
    if (m.n > 100000) BOOST_TEST(est < 2.0 * m.bytes);
  }
  // denser lattices have longer neighbour lists
  BOOST_TEST(memory_bytes(1000, BackendKind::optimized, 2 * 39.2) > memory_bytes(1000, BackendKind::optimized, 39.2));
}

BOOST_AUTO_TEST_CASE(a_jittered_plate_moves_each_site_by_at_most_its_share_the_same_way_every_build) {
  // particles.plate.jitter = j: every solid site within j d per axis of its lattice site (d = a / sqrt 2 on fcc),
  // the displacements centred (mean of a uniform on [-j d, j d]: 0, standard error j d / sqrt(3 N)) and spread
  // over the whole range (the largest |dx| beyond 0.9 j d for N ~ 1000), the same wall for the same seed, another
  // for another seed, j = 0 the lattice itself, j beyond 0.3 refused by name
  const double a = 0.4672951871697985, d = a / std::numbers::sqrt2, L = 8 * a;
  auto plate = [&](const std::string& extra) {
    std::ostringstream s;
    s << std::setprecision(17) << "[scene]\nseed = 5\n[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
      << ", 4]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
      << "[[particles]]\ntype = \"plate\"\nsurface = 0.0\n"
      << extra;
    Scene sc = parse_scene(s.str(), "plate.toml");
    return build_particles(sc);
  };
  const ParticleSet lattice = plate(""), j1 = plate("jitter = 0.2\n"), j2 = plate("jitter = 0.2\n");
  BOOST_TEST_REQUIRE(j1.size() == lattice.size());
  BOOST_TEST(lattice.size() > 500u);
  Vec3 mean = Vec3::Zero();
  double largest = 0.0;
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    const Vec3 dx = j1.x[i] - lattice.x[i];
    BOOST_TEST(dx.cwiseAbs().maxCoeff() <= 0.2 * d + 1e-12);
    BOOST_TEST(j1.x[i] == j2.x[i]);
    mean += dx;
    largest = std::max(largest, dx.cwiseAbs().maxCoeff());
  }
  mean /= static_cast<double>(lattice.size());
  BOOST_TEST(mean.cwiseAbs().maxCoeff() <= 4.0 * 0.2 * d / std::sqrt(3.0 * static_cast<double>(lattice.size())));
  BOOST_TEST(largest > 0.9 * 0.2 * d);
  const ParticleSet j3 = [&] {
    std::ostringstream s;
    s << std::setprecision(17) << "[scene]\nseed = 6\n[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
      << ", 4]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\"]\n[run]\nsteps = 1\n"
      << "[[particles]]\ntype = \"plate\"\nsurface = 0.0\njitter = 0.2\n";
    Scene sc = parse_scene(s.str(), "plate.toml");
    return build_particles(sc);
  }();
  std::size_t same = 0;
  for (std::size_t i = 0; i < lattice.size(); ++i) same += j3.x[i] == j1.x[i];
  BOOST_TEST(same == 0u);
  const ParticleSet zero = plate("jitter = 0\n");
  for (std::size_t i = 0; i < lattice.size(); ++i) BOOST_TEST(zero.x[i] == lattice.x[i]);
  try {
    plate("jitter = 0.4\n");
    BOOST_ERROR("jitter = 0.4 accepted");
  } catch (const SceneError& e) {
    BOOST_TEST(std::string(e.what()).find("jitter") != std::string::npos, e.what());
  }
  // Morris's wall velocity reads each solid's depth from its layer: a jittered plate is refused by name
  std::ostringstream morris;
  morris << std::setprecision(17) << "[domain]\nlo = [0, 0, -1.5]\nhi = [" << L << ", " << L
         << ", 4]\nperiodic = [true, true, false]\n[physics]\neffects = [\"pressure\", \"viscosity\"]\n"
         << "wall_velocity = \"morris\"\n[run]\nsteps = 1\n[[particles]]\ntype = \"plate\"\nsurface = 0.0\n"
         << "jitter = 0.1\n";
  try {
    Scene sc = parse_scene(morris.str(), "morris.toml");
    (void)build_particles(sc);
    BOOST_ERROR("a jittered plate with wall_velocity = morris accepted");
  } catch (const SceneError& e) {
    BOOST_TEST(
        std::string(e.what()).find("particles.0 (plate): jitter > 0 with physics.wall_velocity") != std::string::npos,
        e.what());
  }
}
