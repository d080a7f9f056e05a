#include "suite/runner.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/run_output.hpp"
#include "runs/run.hpp"

namespace pfsph::verify {

double fcc_cell() { return io::default_spacing(io::Lattice::fcc, 39.2, 1.0); }

std::string toml(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  std::string t = s.str();
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // a TOML float
  return t;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

CaseResult start_case(const Context& ctx, const char* name) {
  CaseResult r;
  r.name = name;
  r.mode = ctx.smoke ? "smoke" : ctx.quick ? "quick" : "full";
  return r;
}

Run start_run(const std::string& toml, const std::string& name, const Context& ctx, std::optional<BackendKind> backend,
              const std::function<void(ParticleSet&)>& edit) {
  runs::Run opened = runs::open(
      io::parse_scene(toml, name), {backend.value_or(ctx.backend), ctx.threads},
      [&ctx](const std::string& m) { ctx.say(m); }, edit);
  for (const auto& w : opened.scene.warnings) ctx.say("warning: " + name + ": " + w);
  Run r;
  r.scene = std::move(opened.scene);
  r.sim = std::move(opened.sim);
  r.sim->initialize();
  return r;
}

void run_sampling(Simulation& sim, std::uint64_t every, const std::function<void(const Simulation&)>& sample,
                  bool during_settle) {
  while (!sim.done()) {
    sim.step();
    if ((during_settle || !sim.settling()) && every > 0 && sim.step_index() % every == 0) sample(sim);
  }
}

void Table::write(const Context& ctx, CaseResult& r, const std::string& file, const std::string& comment) const {
  io::write_atomically(ctx.out / file, [&](std::ostream& o) {
    o << "# pfsph " << ctx.suite << " " << r.name << " ("
      << (ctx.smoke   ? "smoke"
          : ctx.quick ? "quick"
                      : "full")
      << "), " << io::build_version() << ", backend " << to_string(ctx.backend) << "\n";
    if (!comment.empty()) o << "# " << comment << "\n";
    for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << columns[c];
    o << "\n" << std::setprecision(12);
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) o << (c ? "," : "") << row[c];
      o << "\n";
    }
  });
  r.data_files.push_back(file);
}

}  // namespace pfsph::verify
