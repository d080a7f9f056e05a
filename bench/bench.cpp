#include "bench/bench.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "optimized/optimized_backend.hpp"
#include "runs/run.hpp"

namespace pfsph::bench {

namespace {

constexpr double kLattice = 0.4672951871697985;  // fcc cube side for n = 39.2 (4 / a^3)

/// Busy jiffies of the whole machine (all CPUs) from /proc/stat.
double machine_busy_seconds() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (!(f >> cpu >> user >> nice >> sys >> idle >> iowait >> irq >> softirq >> steal)) return 0.0;
  return (user + nice + sys + irq + softirq + steal) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double own_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// The bulk liquid (and the plate), and a run configuration for it.
void build(const Options& o, RunConfig& cfg, ParticleSet& p) {
  const int k = std::max(3, static_cast<int>(std::lround(std::cbrt(static_cast<double>(o.n) / 4.0))));
  const double L = k * kLattice;
  if (L < 2.0)
    throw std::invalid_argument("bench: --n " + std::to_string(o.n) + " gives a periodic box of side " +
                                std::to_string(L) + " h, below the 2 h a periodic axis needs; use --n 500 or more");
  cfg.box.lo = Vec3::Zero();
  cfg.box.hi = Vec3::Constant(L);
  cfg.box.periodic = {true, true, !o.walls};
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 basis[4] = {{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}};
  auto block = [&](int z0, int z1, Kind kind) {
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        for (int l = z0; l < z1; ++l)
          for (const auto& b : basis) {
            Vec3 x = kLattice * (Vec3(i, j, l) + b + Vec3::Constant(0.25));
            if (kind == Kind::fluid) x += o.jitter * kLattice * Vec3(u(rng), u(rng), u(rng));
            std::array<int, 3> im{0, 0, 0};
            cfg.box.wrap(x, im);
            p.add(kind, x, kind == Kind::fluid ? Vec3(1e-3 * Vec3(u(rng), u(rng), u(rng))) : Vec3::Zero());
          }
  };
  block(0, k, Kind::fluid);
  if (o.walls) {
    block(-3, 0, Kind::solid);  // 3 fcc cells = 1.4 h of wall, as the plate generator makes
    cfg.box.lo[2] = -3 * kLattice;
    cfg.box.hi[2] = L + 2.0;
    if (o.wall_velocity == model::WallVelocity::morris) {
      // morris needs the plate's surface (model.md §8: a quarter cell above the top layer centres, z = 0):
      // declared only then, so that the other options time the same steps as before (no wall guard)
      WallRegion w;
      w.name = "bench plate";
      w.z_lo = -2.75 * kLattice;
      w.z_hi = -0.25 * kLattice;
      w.surface = 0.0;
      cfg.walls.push_back(w);
    }
  }
  cfg.params.wall_velocity = o.wall_velocity;
  p.resize_fields();
  cfg.effects = o.effects;
  cfg.params.kT = o.effects.noise() ? o.kT : 0.0;
  cfg.params.noise_distribution = o.noise_distribution;
  cfg.params.s_sf = 0.5 * cfg.params.s_ff;
  cfg.integrator.dt = o.dt;
  cfg.integrator.force = true;  // a benchmark times steps; stability is the scenes' business
  cfg.seed = o.seed;
  cfg.mach_limit = 1e300;
}

}  // namespace

Result run(const Options& o) {
  if (o.reps < 1) throw std::invalid_argument("bench: --reps must be >= 1");
  Result r;
  r.options = o;
  RunConfig cfg;
  ParticleSet p;
  build(o, cfg, p);
  r.fluid = p.count(Kind::fluid);
  r.solid = p.count(Kind::solid);
  Simulation sim = runs::open_simulation(cfg, std::move(p), {o.backend, o.threads, o.skin});
  r.threads = sim.backend().threads();
  sim.initialize();
  r.nn = static_cast<double>(sim.forces().pairs) / static_cast<double>(r.fluid);
  // unique pairs: each fluid-fluid pair once (counted twice in pairs), each fluid-solid pair once
  r.unique_pairs_per_step = 0.5 * static_cast<double>(sim.forces().pairs + sim.forces().solid_pairs);

  // Steps per repeat: about a second's worth, from one timed warm-up step.
  auto t0 = std::chrono::steady_clock::now();
  sim.step();
  const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = o.steps > 0 ? o.steps : std::clamp(static_cast<int>(1.0 / std::max(first, 1e-6)), 2, 200);

  const auto* opt = dynamic_cast<const OptimizedBackend*>(&sim.backend());
  const std::uint64_t builds0 = opt ? opt->pair_finder().builds() : 0;
  const OptimizedBackend::Timings tm0 = opt ? opt->timings() : OptimizedBackend::Timings{};
  std::vector<double> per_step;
  const double busy0 = machine_busy_seconds(), own0 = own_cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < o.reps; ++rep) {
    const auto a = std::chrono::steady_clock::now();
    for (int s = 0; s < r.steps; ++s) sim.step();
    per_step.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count() / r.steps);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  r.others_cores = std::max(0.0, (machine_busy_seconds() - busy0 - (own_cpu_seconds() - own0)) / wall);
  std::sort(per_step.begin(), per_step.end());
  r.t_min = per_step.front();
  r.t_max = per_step.back();
  r.t_med = per_step.size() % 2 ? per_step[per_step.size() / 2]
                                : 0.5 * (per_step[per_step.size() / 2 - 1] + per_step[per_step.size() / 2]);
  if (opt) {
    r.list_builds_per_step =
        static_cast<double>(opt->pair_finder().builds() - builds0) / static_cast<double>(o.reps * r.steps);
    r.backend_bytes = static_cast<double>(opt->bytes());
    const auto& f = opt->pair_finder();
    r.list_entries_per_pair =
        static_cast<double>(f.ff_list().size() + f.fs_list().size()) / std::max(1.0, r.unique_pairs_per_step);
    const auto& tm = opt->timings();
    const double calls = static_cast<double>(tm.calls - tm0.calls);
    r.t_lists = (tm.lists - tm0.lists) / calls;
    r.t_density = (tm.density - tm0.density) / calls;
    r.t_force = (tm.force - tm0.force) / calls;
    r.t_copy = (tm.load - tm0.load + tm.store - tm0.store) / calls;
  }
  const std::size_t n = sim.particles().size();
  // What the time loop holds per particle: the particle set (id, kind, x, v, a, rho, P, image), the
  // force output (rho, P, a, virial, epot) and the predicted velocities.
  constexpr std::size_t particle =
      sizeof(std::uint32_t) + sizeof(Kind) + 3 * sizeof(Vec3) + 2 * sizeof(double) + sizeof(std::array<int, 3>);
  constexpr std::size_t forces = 3 * sizeof(double) + 2 * sizeof(Vec3);
  r.simulation_bytes = static_cast<double>(n * (particle + forces + sizeof(Vec3)));
  r.peak_rss_bytes = io::peak_rss_bytes();
  std::ostringstream label;
  if (o.label.empty()) {
    label << (o.backend == BackendKind::optimized ? "bulk" : "bulk reference") << (o.walls ? "+plate" : "") << " "
          << o.effects.to_string()
          << (o.effects.noise() && o.noise_distribution != model::NoiseDistribution::gaussian
                  ? std::string(" (") + model::to_string(o.noise_distribution) + ")"
                  : std::string())
          << (o.walls && o.wall_velocity != model::WallVelocity::wall
                  ? std::string(" wall_velocity=") + model::to_string(o.wall_velocity)
                  : std::string());
    r.label = label.str();
  } else {
    r.label = o.label;
  }
  return r;
}

std::string result_line(const Result& r) {
  std::ostringstream s;
  s.precision(6);
  const double pairs_per_s_core = r.unique_pairs_per_step / (r.t_med * r.threads);
  s << "RESULT {\"code\": \"pfsph\", \"label\": \"" << r.label << "\", \"par\": \""
    << (r.threads > 1 ? "omp" : "serial") << "\", \"cores\": " << r.threads << ", \"N\": " << r.fluid
    << ", \"nn\": " << r.nn << ", \"t_step_med_s\": " << r.t_med << ", \"t_step_min_s\": " << r.t_min
    << ", \"t_step_max_s\": " << r.t_max << ", \"passes\": 2, \"reps\": " << r.options.reps
    << ", \"others_cores\": " << r.others_cores << ", \"backend\": \"" << to_string(r.options.backend)
    << "\", \"effects\": \"" << r.options.effects.to_string()
    << "\", \"walls\": " << (r.options.walls ? "true" : "false") << ", \"solid\": " << r.solid
    << ", \"kT\": " << (r.options.effects.noise() ? r.options.kT : 0.0) << ", \"noise_distribution\": \""
    << model::to_string(r.options.noise_distribution) << "\", \"wall_velocity\": \""
    << model::to_string(r.options.wall_velocity) << "\", \"skin\": " << r.options.skin << ", \"steps\": " << r.steps
    << ", \"pairs_per_s_per_core\": " << pairs_per_s_core << ", \"list_builds_per_step\": " << r.list_builds_per_step
    << ", \"peak_rss_bytes\": " << r.peak_rss_bytes
    << ", \"rss_bytes_per_particle\": " << r.peak_rss_bytes / static_cast<double>(r.fluid + r.solid)
    << ", \"backend_bytes_per_particle\": " << r.backend_bytes / static_cast<double>(r.fluid + r.solid)
    << ", \"simulation_bytes_per_particle\": " << r.simulation_bytes / static_cast<double>(r.fluid + r.solid)
    << ", \"t_lists_s\": " << r.t_lists << ", \"t_density_s\": " << r.t_density << ", \"t_force_s\": " << r.t_force
    << ", \"t_copy_s\": " << r.t_copy << ", \"list_entries_per_pair\": " << r.list_entries_per_pair << "}";
  return s.str();
}

}  // namespace pfsph::bench
