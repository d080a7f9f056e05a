#include "runs/lammps_export.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/input_file.hpp"
#include "io/run_folder.hpp"
#include "io/run_output.hpp"
#include "io/scene_diff.hpp"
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

std::uint64_t lammps_steps(const RunConfig& run, const std::function<bool(const RunState&)>& done_at) {
  if (!run.end_time) {
    if (run.steps > kMaxLammpsSteps)
      throw std::invalid_argument("run.steps = " + std::to_string(run.steps) + " is more than the " +
                                  std::to_string(kMaxLammpsSteps) + " steps a LAMMPS run command takes");
    return run.steps;
  }
  const double dt = run.integrator.dt, T = *run.end_time;
  const double estimate = std::ceil(T / dt);  // the closed form; the summed clock differs by round-off only
  if (!(estimate <= static_cast<double>(kMaxLammpsSteps))) {
    std::ostringstream m;
    m << std::setprecision(6) << "run.end_time = " << T << " at integrator.dt = " << dt << " is about " << estimate
      << " steps, more than the " << kMaxLammpsSteps << " a LAMMPS run command takes (lower run.end_time)";
    throw std::invalid_argument(m.str());
  }
  RunState s;  // pfsph's clock, summed step by step as Simulation::step sums it
  s.settle_end_time = 0.0;
  s.dt = dt;
  std::uint64_t steps = 0;
  while (!done_at(s)) {
    s.step = ++steps;
    s.time += dt;
    if (steps > kMaxLammpsSteps)
      throw std::invalid_argument("run.end_time: pfsph's clock does not reach it within " +
                                  std::to_string(kMaxLammpsSteps) + " steps");
  }
  return steps;
}

namespace {

/// FNV-1a of a file's content: what export.toml records of each file it wrote.
std::string digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string file_text(const std::filesystem::path& f) {
  return io::read_input_file(f, {"exported file", std::uint64_t{1} << 40, ""});
}

/// The export folder as pfsph run treats its output folder: a lock (export.lock), a refusal of files pfsph
/// did not write or that were changed since (export.toml records each file's digest) and of another
/// scene's export, unless `force`; then the files, each atomically, and export.toml last.
void write_export_folder(const std::filesystem::path& dir,
                         const std::vector<std::pair<std::string, std::string>>& files, const std::string& resolved,
                         bool force) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const io::FolderLock lock(dir / "export.lock");
  if (!lock.held())
    throw std::invalid_argument("export folder " + dir.string() +
                                " is in use by another pfsph export-lammps (it holds export.lock); wait for it to "
                                "end or choose another folder");
  const fs::path record = dir / "export.toml";
  std::map<std::string, std::string> recorded;  // file -> digest
  std::string recorded_scene;
  if (fs::exists(record)) {
    std::istringstream in(file_text(record));
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("# file ", 0) == 0) {
        const auto sp = l.find(' ', 7);
        if (sp != std::string::npos) recorded[l.substr(7, sp - 7)] = l.substr(sp + 1);
      } else if (l.rfind("# ", 0) != 0 || l.rfind("# resolved scene", 0) == 0) {
        recorded_scene += l + "\n";
      }
    }
  }
  std::string foreign, changed;
  for (const auto& [name, text] : files) {
    if (!fs::exists(dir / name)) continue;
    const auto it = recorded.find(name);
    if (it == recorded.end())
      foreign += (foreign.empty() ? "" : ", ") + name;
    else if (digest(file_text(dir / name)) != it->second)
      changed += (changed.empty() ? "" : ", ") + name;
  }
  const std::string refuse = "export folder " + dir.string() + " holds ";
  if (!force) {
    if (!foreign.empty())
      throw std::invalid_argument(refuse + "files pfsph export-lammps did not write (" + foreign +
                                  "); choose another folder, or pass --force to replace them");
    if (!changed.empty())
      throw std::invalid_argument(refuse + "files changed since pfsph export-lammps wrote them (" + changed +
                                  "); choose another folder, or pass --force to replace them");
    if (!recorded_scene.empty()) {
      std::string differs;
      for (const auto& c : io::scene_changes(recorded_scene, resolved, record.string(), "this scene", true))
        differs += (differs.empty() ? "" : ", ") + c.text();
      if (!differs.empty())
        throw std::invalid_argument(refuse + "the export of another scene (" + io::one_line(differs) +
                                    "); choose another folder, or pass --force to replace it");
    }
  }
  // export.toml is removed first and written last: a set interrupted half-way is refused by the next export
  std::error_code ec;
  fs::remove(record, ec);
  for (const auto& file : files)  // (a structured binding is not captured by clang's lambdas)
    io::write_atomically(dir / file.first, [&](std::ostream& o) { o << file.second; });
  io::write_atomically(record, [&](std::ostream& o) {
    o << "# pfsph export-lammps: the files it wrote into this folder and their digests (FNV-1a); a file\n"
      << "# changed since, or another scene's export, is refused unless --force\n";
    for (const auto& [name, text] : files) o << "# file " << name << ' ' << digest(text) << "\n";
    o << resolved;
  });
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

}  // namespace

std::uint64_t export_lammps(io::Scene scene, const std::filesystem::path& dir,
                            const std::function<void(const std::string&)>& log, bool force, int threads) {
  const RunConfig run = scene.run;
  check_lammps_export(run, "export-lammps " + scene.file.string());
  // what pfsph checks at the start, checked by pfsph: open and initialise the run (one force pass)
  const std::string name = scene.name;
  const io::OutputSpec output = scene.output;
  const std::string resolved = io::resolved_toml(scene);
  Run r = open(std::move(scene), Engine{BackendKind::optimized, threads});
  if (log)
    for (const auto& w : r.scene.warnings) log("warning: " + w);
  r.sim->initialize();
  const ParticleSet& p = r.sim->particles();
  // the steps pfsph runs: its own stopping rule on its own summed clock (no settling: refused above),
  // bounded first in closed form, before the clock is summed
  const std::uint64_t steps = lammps_steps(run, [&](const RunState& s) { return r.sim->done_at(s); });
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

  std::ostringstream data_text, input_text;
  {
    std::ostream& o = data_text;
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
  }
  {
    std::ostream& o = input_text;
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
  }
  write_export_folder(dir,
                      {{"scene.toml", resolved}, {"data.lammps", data_text.str()}, {"in.lammps", input_text.str()}},
                      resolved, force);

  return steps;
}

}  // namespace pfsph::runs
