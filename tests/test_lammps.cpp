// pfsph against pfsph-lammps (lammps/: the model as a LAMMPS pair style and integrator fix), CTest label
// `lammps` (issue 20). Each case exports a scene with runs::export_lammps (what `pfsph export-lammps` runs),
// runs pfsph-lammps under mpirun on 1 or 2 ranks, and compares its final dump with pfsph in this process.
//
// Tolerances:
//  - one state (run 0), derived: both codes evaluate the same pair functions on the same positions; they
//    differ in the order of the sums (LAMMPS's neighbour order against the reference's index order) and in
//    the rounding of a ghost's shifted position (x_j + L, then x_i - (x_j + L), against pfsph's minimum
//    image (x_i - x_j) - L). A sum of n terms in another order differs by at most about n eps sum |terms|;
//    with n = 176 neighbours within h (the fcc lattice at n0 = 39.2; about 164 in a liquid) that is
//    4e-14 of the sum of magnitudes. A density differs by the same bound relative to rho (every term is
//    positive). The EOS turns it into an absolute pressure error c^2 delta rho, which is small against
//    S_a = sum_j |a_ij| + |body| (computed here by the model's own pair function; it holds the pair's
//    cohesion and viscous terms too) though not against P itself where P is near zero. The test allows
//    1e-12 of S_a and of rho: the bound, 25 times the estimate.
//  - 200 steps (a drop on a plate, with a moving plate; the noise box): not derived. Round-off grows with
//    the dynamics at a rate no bound here predicts, so the bound is the issue's, 1e-9 h in position; the
//    measured difference (4e-15 h) says it has not grown in 200 steps. For the noise run T_kin of the fluid
//    must agree to 1e-9 relative: both codes draw the same random numbers (keyed by step and particle ids).
//  - 1 and 2 ranks: the same bound (the rank count changes only the order of sums and the ghosts).
// The checker is shown to fail: a LAMMPS run of another s_ff exceeds the one-state tolerance by orders
// of magnitude; each wall option is shown to change the forces it is compared on.
#define BOOST_TEST_MODULE lammps
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "model/pair.hpp"
#include "runs/lammps_export.hpp"
#include "runs/run.hpp"

namespace fs = std::filesystem;
using namespace pfsph;

namespace {

const std::string source = PFSPH_SOURCE_DIR;
const std::string lammps_bin = PFSPH_LAMMPS_BINARY;

struct Atom {
  int id = 0, type = 0;
  Vec3 x, v, f;
  double rho = 0.0;
};

std::vector<Atom> read_dump(const fs::path& file) {
  std::ifstream in(file);
  BOOST_REQUIRE_MESSAGE(in, "no dump " << file);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::vector<Atom> atoms;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Atom a;
    s >> a.id >> a.type >> a.x[0] >> a.x[1] >> a.x[2] >> a.v[0] >> a.v[1] >> a.v[2] >> a.f[0] >> a.f[1] >> a.f[2] >>
        a.rho;
    BOOST_REQUIRE_MESSAGE(s, "unreadable dump line: " << line);
    atoms.push_back(a);
  }
  std::sort(atoms.begin(), atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  return atoms;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pfsph-test-lammps-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// Runs pfsph-lammps on `ranks` MPI ranks in `dir` on `input`; returns its final dump (none: an empty list).
std::vector<Atom> run_lammps(const fs::path& dir, int ranks, const std::string& input = "in.lammps") {
  const std::string cmd = "cd '" + dir.string() +
                          "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 mpirun "
                          "--oversubscribe -np " +
                          std::to_string(ranks) + " '" + lammps_bin + "' -in " + input +
                          " -log log.lammps -screen none > lammps.out 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::ifstream out(dir / "lammps.out");
    std::stringstream s;
    s << out.rdbuf();
    BOOST_FAIL("pfsph-lammps failed (" << rc << "): " << s.str());
  }
  if (!fs::exists(dir / "final.dump")) return {};
  return read_dump(dir / "final.dump");
}

io::Scene scene(const std::string& file, std::vector<std::string> sets) {
  return io::load_scene(source + "/scenes/" + file, sets);
}

/// Exports `s` to a fresh folder and runs it on LAMMPS.
std::vector<Atom> lammps_of(io::Scene s, const std::string& name, int ranks) {
  const fs::path dir = fresh_dir(name);
  runs::export_lammps(s, dir);
  auto atoms = run_lammps(dir, ranks);
  fs::remove_all(dir);
  return atoms;
}

/// pfsph's state after `steps` steps on `backend` (one thread).
std::unique_ptr<Simulation> pfsph_after(io::Scene s, BackendKind backend, std::uint64_t steps) {
  auto r = runs::open(std::move(s), {backend, 1});
  r.sim->initialize();
  for (std::uint64_t k = 0; k < steps; ++k) r.sim->step();
  return std::move(r.sim);
}

struct StateError {
  double a = 0.0, rho = 0.0;  ///< max over fluid of |difference| / sum of magnitudes
};

/// One state: densities and accelerations of pfsph's reference backend against LAMMPS's, each relative
/// to its sum of magnitudes (S_a from the model's pair function, S_rho = rho).
StateError state_error(const Simulation& sim, const io::Scene& s, const std::vector<Atom>& lmp) {
  const auto& p = sim.particles();  // before any step: its velocities are those the force pass saw
  BOOST_REQUIRE_EQUAL(lmp.size(), p.size());
  const model::PairContext ctx = sim.pair_context(0, sim.dt());
  const double h2 = s.run.params.h * s.run.params.h;
  StateError e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    const Atom& a = lmp[p.id[i]];
    BOOST_REQUIRE_EQUAL(a.id, static_cast<int>(p.id[i]) + 1);
    double S = model::body_acceleration(s.run.effects, sim.body_force(), p.x[i]).norm();
    const model::PairSide si{p.v[i], p.rho[i], p.P[i], p.id[i]};
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const Vec3 rij = s.run.box.displacement(p.x[i], p.x[j]);
      if (rij.squaredNorm() >= h2) continue;
      const model::PairSide sj{p.v[j], p.rho[j], p.P[j], p.id[j], sim.wall_depth().empty() ? 0.0 : sim.wall_depth()[j]};
      S += model::pair_acceleration(s.run.effects, ctx, rij, rij.norm(), si, sj, !p.is_fluid(j)).norm();
    }
    e.a = std::max(e.a, (a.f / s.run.params.mass - p.a[i]).norm() / S);
    e.rho = std::max(e.rho, std::abs(a.rho - p.rho[i]) / p.rho[i]);
  }
  return e;
}

/// Largest position difference (minimum image) between pfsph and LAMMPS, in h.
double position_error(const ParticleSet& p, const model::Box& box, const std::vector<Atom>& lmp) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) e = std::max(e, box.displacement(p.x[i], lmp[p.id[i]].x).norm());
  return e;
}

double position_error(const std::vector<Atom>& a, const std::vector<Atom>& b, const model::Box& box) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, box.displacement(a[i].x, b[i].x).norm());
  return e;
}

/// T_kin = 2 E_kin / (3 (N - 1)) of the fluid (verification/thermostat.cpp; LAMMPS's compute temp).
double kinetic_temperature(const std::vector<Vec3>& v, double m) {
  double e = 0.0;
  for (const auto& u : v) e += 0.5 * m * u.squaredNorm();
  return 2.0 * e / (3.0 * (static_cast<double>(v.size()) - 1.0));
}

const std::vector<std::string> kDropAtRest = {"settle.steps=0", "run.steps=0"};
/// The drop moving against a moving plate: the viscous term, the wall velocity options and the noise's
/// velocity-independent part all act in the one-state comparison (at rest v_ij = 0 would hide them).
const std::vector<std::string> kDropMoving = {"settle.steps=0", "run.steps=0", "particles.1.velocity=[0.05,0.02,-0.03]",
                                              "particles.0.velocity=[-0.01,0,0]"};

}  // namespace

BOOST_AUTO_TEST_CASE(one_state_densities_and_accelerations) {
  // the demo's drop on its plate, and the other wall options and the noise variants on it
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"physics.wall_pressure=\"summed\""},
      {"physics.wall_pressure=\"conservative\"", "physics.wall_velocity=\"mirrored\""},
      {"physics.wall_velocity=\"morris\""},
      {"physics.effects=[\"pressure\",\"viscosity\",\"cohesion\",\"adhesion\",\"gravity\",\"noise\"]",
       "physics.kT=1e-4"},
      {"physics.effects=[\"pressure\",\"viscosity\",\"cohesion\",\"adhesion\",\"noise\"]", "physics.kT=1e-4",
       "physics.noise=\"paper\""},
  };
  int k = 0;
  // each wall option must change the forces of the moving drop: else the comparison would not test it
  std::vector<Vec3> first;
  for (auto sets : variants) {
    sets.insert(sets.end(), kDropMoving.begin(), kDropMoving.end());
    const io::Scene s = scene("demo.toml", sets);
    const auto lmp = lammps_of(s, "state" + std::to_string(k++), 1);
    const auto sim = pfsph_after(s, BackendKind::reference, 0);
    const StateError e = state_error(*sim, s, lmp);
    std::string label;
    for (const auto& x : sets) label += x + " ";
    BOOST_TEST_MESSAGE(label << ": max |da|/S_a = " << e.a << ", max |drho|/rho = " << e.rho);
    BOOST_TEST(e.a < 1e-12, label << ": acceleration error " << e.a);
    BOOST_TEST(e.rho < 1e-12, label << ": density error " << e.rho);
    if (first.empty()) {
      for (const auto& a : lmp) first.push_back(a.f);
    } else if (k <= 4) {  // summed; conservative + mirrored; morris: against the default
      double change = 0.0;
      for (std::size_t i = 0; i < lmp.size(); ++i) change = std::max(change, (lmp[i].f - first[i]).norm());
      BOOST_TEST_MESSAGE("  largest force change against the default wall options: " << change);
      BOOST_TEST(change > 1e-6, label);
    }
  }
}

BOOST_AUTO_TEST_CASE(checker_fails_on_another_model) {
  // LAMMPS runs s_ff = 0.2, pfsph 0.18: the one-state check must see it
  std::vector<std::string> sets = kDropAtRest;
  const io::Scene s = scene("demo.toml", sets);
  sets.push_back("physics.s_ff=0.2");
  const auto lmp = lammps_of(scene("demo.toml", sets), "wrong", 1);
  const auto sim = pfsph_after(s, BackendKind::reference, 0);
  const StateError e = state_error(*sim, s, lmp);
  BOOST_TEST_MESSAGE("s_ff 0.2 against 0.18: max |da|/S_a = " << e.a);
  BOOST_TEST(e.a > 1e-6);
}

BOOST_AUTO_TEST_CASE(drop_on_plate_200_steps_on_1_and_2_ranks) {
  // the plate moves along x (a rigid translation across the periodic box): the fix's wall drift and the
  // moving wall's velocity in the viscous term are in the comparison
  const io::Scene s = scene("demo.toml", {"settle.steps=0", "run.steps=200", "particles.0.velocity=[0.02,0,0]"});
  const auto sim = pfsph_after(s, BackendKind::optimized, 200);
  const auto one = lammps_of(s, "traj1", 1);
  const auto two = lammps_of(s, "traj2", 2);
  const double e1 = position_error(sim->particles(), s.run.box, one);
  const double e12 = position_error(one, two, s.run.box);
  BOOST_TEST_MESSAGE("200 steps: max |dx| pfsph - LAMMPS(1 rank) = " << e1 << " h, 1 - 2 ranks = " << e12 << " h");
  BOOST_TEST(e1 < 1e-9);
  BOOST_TEST(e12 < 1e-9);
  // and the drop moved: the comparison is of a dynamic state, not of the initial one
  double moved = 0.0;
  const io::Scene s0 = scene("demo.toml", {"settle.steps=0", "run.steps=0", "particles.0.velocity=[0.02,0,0]"});
  const auto start = pfsph_after(s0, BackendKind::optimized, 0);
  moved = position_error(start->particles(), s.run.box, one);
  BOOST_TEST(moved > 1e-3);
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "no '" << what << "' in the input");
  return text.replace(at, what.size(), with);
}

BOOST_AUTO_TEST_CASE(a_run_split_in_two_and_a_restart_go_on_as_one_run) {
  // issue 33: LAMMPS begins every run command (and a run after read_restart) with a force pass of its own,
  // which read the full-step velocity where pfsph's force of that step read v~: `run 20` + `run 20` drifted
  // by 5.8e-7 h from pfsph (one run 40: 1.8e-15). The fix keeps each step's forces and puts them back. The
  // moving plate and the noise are in the comparison (the noise is keyed by the step).
  const io::Scene s = scene(
      "demo.toml", {"settle.steps=0", "run.steps=40", "particles.0.velocity=[0.02,0,0]",
                    "physics.effects=[\"pressure\",\"viscosity\",\"cohesion\",\"adhesion\",\"gravity\",\"noise\"]",
                    "physics.kT=1e-4"});
  const auto sim = pfsph_after(s, BackendKind::optimized, 40);
  const fs::path dir = fresh_dir("split");
  runs::export_lammps(s, dir);
  const std::string input = slurp(dir / "in.lammps");
  std::ofstream(dir / "split.lammps") << replaced(input, "\nrun 40\n", "\nrun 20\nrun 20\n");
  const auto split = run_lammps(dir, 1, "split.lammps");
  // the first half writes a restart file; a second process reads it and runs the rest
  const auto cut = input.find("\nrun 40\n");
  std::ofstream(dir / "first.lammps") << input.substr(0, cut) << "\nrun 20\nwrite_restart half.restart\n";
  std::string second = replaced(input, "read_data data.lammps", "read_restart half.restart");
  second = replaced(second, "atom_style atomic\n", "");
  second = replaced(
      second.substr(0, second.find("boundary ")) + second.substr(second.find('\n', second.find("boundary ")) + 1),
      "\nrun 40\n", "\nrun 20\n");
  std::ofstream(dir / "second.lammps") << second;
  fs::remove(dir / "final.dump");
  BOOST_TEST(run_lammps(dir, 1, "first.lammps").empty());
  const auto restarted = run_lammps(dir, 2, "second.lammps");
  const double e_split = position_error(sim->particles(), s.run.box, split);
  const double e_restart = position_error(sim->particles(), s.run.box, restarted);
  BOOST_TEST_MESSAGE("40 steps: max |dx| pfsph - LAMMPS run 20 + run 20 = "
                     << e_split << " h, run 20 + restart + run 20 = " << e_restart << " h");
  BOOST_TEST(e_split < 1e-9);
  BOOST_TEST(e_restart < 1e-9);
  BOOST_TEST(slurp(dir / "log.lammps").find("have no force of step") == std::string::npos);
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(noise_kinetic_temperature) {
  // the thermostat box (consistent noise, kT* = 3e-6), 200 steps: the same random numbers in both codes
  const io::Scene s = scene("thermostat-box.toml", {"run.steps=200"});
  const auto sim = pfsph_after(s, BackendKind::optimized, 200);
  const auto lmp = lammps_of(s, "noise", 2);
  std::vector<Vec3> vp, vl;
  for (std::size_t i = 0; i < sim->particles().size(); ++i) {
    vp.push_back(sim->particles().v[i]);
    vl.push_back(lmp[sim->particles().id[i]].v);
  }
  const double Tp = kinetic_temperature(vp, s.run.params.mass), Tl = kinetic_temperature(vl, s.run.params.mass);
  BOOST_TEST_MESSAGE("noise, 200 steps: T_kin pfsph " << Tp << ", LAMMPS (2 ranks) " << Tl << ", relative difference "
                                                      << std::abs(Tl - Tp) / Tp);
  BOOST_TEST(Tp > 0.1 * s.run.params.kT);  // the noise acted
  BOOST_TEST(std::abs(Tl - Tp) / Tp < 1e-9);
  BOOST_TEST(position_error(sim->particles(), s.run.box, lmp) < 1e-9);
}

BOOST_AUTO_TEST_CASE(refusals_name_the_key) {
  io::Scene s = scene("demo.toml", {});  // settle.steps = 300
  const fs::path dir = fresh_dir("refused");
  try {
    runs::export_lammps(s, dir);
    BOOST_FAIL("the demo's settling was carried over");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("settle.steps = 300") != std::string::npos, e.what());
  }
  BOOST_TEST(!fs::exists(dir / "in.lammps"));
  const auto why =
      runs::lammps_export_problems(scene("demo.toml", {"settle.steps=0", "integrator.adaptive=true",
                                                       "integrator.lambda=0.6", "physics.wall_velocity=\"morris\""})
                                       .run);
  BOOST_TEST(why.size() == 2u);  // morris is carried over (the data file's Depths section)
  // the pair style refuses such a scene too, by name, through LAMMPS's error
  io::Scene ok = scene("demo.toml", kDropAtRest);
  runs::export_lammps(ok, dir);
  std::string text;  // the exported scene, made adaptive: what a user editing it by hand could do
  {
    std::ifstream f(dir / "scene.toml");
    std::stringstream ss;
    ss << f.rdbuf();
    text = ss.str();
  }
  const auto at = text.find("adaptive = false");
  BOOST_REQUIRE(at != std::string::npos);
  text.replace(at, 16, "adaptive = true");
  {
    std::ofstream f(dir / "scene.toml");
    f << text;
  }
  const std::string cmd = "cd '" + dir.string() + "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
                          lammps_bin + "' -in in.lammps -log none > lammps.out 2>&1";
  BOOST_TEST(std::system(cmd.c_str()) != 0);
  std::ifstream out(dir / "lammps.out");
  std::stringstream ss;
  ss << out.rdbuf();
  BOOST_TEST(ss.str().find("integrator.adaptive = true") != std::string::npos, ss.str());
  fs::remove_all(dir);
}
