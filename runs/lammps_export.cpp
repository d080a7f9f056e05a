#include "runs/lammps_export.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/simulation.hpp"
#include "io/atomic_file.hpp"
#include "runs/run.hpp"

namespace pfsph::runs {

std::vector<std::string> lammps_export_problems(const RunConfig& run) {
  std::vector<std::string> why;
  for (const auto& s : run.schedules)
    why.push_back(std::string("schedule of ") + to_string(s.param) +
                  ": pfsph-lammps applies the scene's constant values (a scheduled parameter is not carried over)");
  if (run.settle.steps > 0)
    why.push_back("settle.steps = " + std::to_string(run.settle.steps) +
                  ": the damped settling is not carried over (settle the drop with pfsph and export its checkpoint's "
                  "state, or set settle.steps = 0)");
  if (run.integrator.adaptive)
    why.push_back("integrator.adaptive = true: LAMMPS runs a fixed dt (set integrator.adaptive = false)");
  if (run.integrator.lambda != 0.5) {
    std::ostringstream m;
    m << "integrator.lambda = " << run.integrator.lambda
      << ": only lambda = 1/2 is carried over, where the predicted velocity v~ equals the half-kick velocity that "
         "LAMMPS communicates to the ghosts";
    why.push_back(m.str());
  }
  if (run.params.wall_repulsion == model::WallRepulsion::plane)
    why.push_back(
        "physics.wall_repulsion = plane: the plates' backstop needs the plates' regions, which the pair style does "
        "not rebuild (set wall_repulsion = none)");
  return why;
}

void check_lammps_export(const RunConfig& run, const std::string& what) {
  const auto why = lammps_export_problems(run);
  if (why.empty()) return;
  std::string m = what + ": the scene cannot run on LAMMPS as it runs in pfsph:";
  for (const auto& w : why) m += "\n  - " + w;
  throw std::invalid_argument(m);
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

}  // namespace

std::uint64_t export_lammps(io::Scene scene, const std::filesystem::path& dir,
                            const std::function<void(const std::string&)>& log) {
  const RunConfig run = scene.run;
  check_lammps_export(run, "export-lammps " + scene.file.string());
  // what pfsph checks at the start, checked by pfsph: open and initialise the run (one force pass)
  const std::string name = scene.name;
  const io::OutputSpec output = scene.output;
  const std::string resolved = io::resolved_toml(scene);
  Run r = open(std::move(scene), Engine{BackendKind::optimized, 0});
  if (log)
    for (const auto& w : r.scene.warnings) log("warning: " + w);
  r.sim->initialize();
  const ParticleSet& p = r.sim->particles();
  // the steps pfsph runs: its own stopping rule on its own summed clock (no settling: refused above)
  std::uint64_t steps = run.steps;
  if (run.end_time) {
    RunState s;
    s.settle_end_time = 0.0;
    steps = 0;
    while (!r.sim->done_at(s)) {
      s.step = ++steps;
      s.time += run.integrator.dt;
    }
  }
  std::filesystem::create_directories(dir);
  const auto& box = run.box;
  const double m = run.params.mass;
  const double h = run.params.h;
  // Open axes: LAMMPS's box must hold every particle; pfsph's open axes are unbounded, and LAMMPS's
  // shrink-wrap with a minimum (m) keeps at least pfsph's box and grows with the particles.
  Vec3 lo = box.lo, hi = box.hi;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (!box.periodic[d]) lo[d] = std::min(lo[d], p.x[i][d]), hi[d] = std::max(hi[d], p.x[i][d]);
  const bool has_solid = p.count(Kind::solid) > 0;
  // wall_velocity = morris: each wall atom's signed depth behind its plate (the Simulation's wall_depths), a
  // per-atom property the pair style reads for ghosts too
  const bool morris = run.params.wall_velocity == model::WallVelocity::morris;
  const std::vector<double>& depth = r.sim->wall_depth();

  io::write_atomically(dir / "scene.toml", [&](std::ostream& o) { o << resolved; });
  io::write_atomically(dir / "data.lammps", [&](std::ostream& o) {
    o << "pfsph scene " << name << " (pfsph export-lammps; tag = pfsph id + 1, type 1 fluid, 2 solid)\n\n";
    o << p.size() << " atoms\n2 atom types\n\n";
    const char* ax[3] = {"x", "y", "z"};
    for (int d = 0; d < 3; ++d) o << num(lo[d]) << ' ' << num(hi[d]) << ' ' << ax[d] << "lo " << ax[d] << "hi\n";
    o << "\nMasses\n\n1 " << num(m) << "\n2 " << num(m) << "\n\nAtoms # atomic\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      o << p.id[i] + 1 << ' ' << (p.is_fluid(i) ? 1 : 2) << ' ' << num(p.x[i][0]) << ' ' << num(p.x[i][1]) << ' '
        << num(p.x[i][2]) << " 0 0 0\n";
    o << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      o << p.id[i] + 1 << ' ' << num(p.v[i][0]) << ' ' << num(p.v[i][1]) << ' ' << num(p.v[i][2]) << '\n';
    if (morris) {
      o << "\nDepths\n\n";
      for (std::size_t i = 0; i < p.size(); ++i) o << p.id[i] + 1 << ' ' << num(depth[i]) << '\n';
    }
  });
  io::write_atomically(dir / "in.lammps", [&](std::ostream& o) {
    o << "# pfsph export-lammps: scene " << name << " on LAMMPS through pfsph-lammps (docs/cluster.md)\n"
      << "#   mpirun -np N pfsph-lammps -in in.lammps\n"
      << "units lj\natom_style atomic\n"
      << "atom_modify map yes sort 0 0.0  # no spatial sort: the atoms' order, and so the sums', stays the data "
         "file's\n"
      << "newton off  # the pair style writes no ghost's force: nothing to send back\n"
      << "boundary " << (box.periodic[0] ? 'p' : 'm') << ' ' << (box.periodic[1] ? 'p' : 'm') << ' '
      << (box.periodic[2] ? 'p' : 'm') << "\n"
      << (morris ? "fix depth all property/atom d_depth ghost yes  # wall_velocity = morris\n" : "")
      << "read_data data.lammps" << (morris ? " fix depth NULL Depths" : "") << "\n"
      << "group fluid type 1\ngroup solid type 2\n"
      << "fix rho all property/atom d_rho\n"
      << "comm_modify vel yes\n"

      << "pair_style pfsph scene.toml\npair_coeff * *\n"
      << "neighbor " << num(0.1 * h) << " bin\nneigh_modify every 1 delay 0 check yes";
    if (has_solid && run.params.wall_pressure != model::WallPressure::summed) o << " exclude type 2 2";
    o << "\nfix integrate all pfsph/verlet\n"
      << "timestep " << num(run.integrator.dt) << "\n"
      << "compute tfluid fluid temp\nthermo_style custom step time c_tfluid ke\nthermo_modify norm no\n"
      << "thermo " << std::max<std::uint64_t>(1, output.series_every) << "\n"
      << "run " << steps << "\n"
      << "write_dump all custom final.dump id type x y z vx vy vz fx fy fz d_rho modify sort id format float "
         "%.17g\n";
  });
  return steps;
}

}  // namespace pfsph::runs
