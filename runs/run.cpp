#include "runs/run.hpp"

#include <stdexcept>

#include "io/checkpoint.hpp"
#include "runs/backend_factory.hpp"

namespace pfsph::runs {

Simulation open_simulation(RunConfig cfg, ParticleSet particles, const Engine& engine, Simulation::Logger log) {
  return Simulation(std::move(cfg), std::move(particles), make_backend(engine.backend, engine.threads, engine.skin),
                    std::move(log));
}

Run open(io::Scene scene, const Engine& engine, Simulation::Logger log, const Edit& edit) {
  Run r;
  r.scene = std::move(scene);
  r.backend = engine.backend;
  ParticleSet particles = io::build_particles(r.scene);
  if (edit) edit(particles);
  r.sim = std::make_unique<Simulation>(open_simulation(r.scene.run, std::move(particles), engine, std::move(log)));
  return r;
}

void resume(Run& run, const std::filesystem::path& checkpoint) {
  io::Checkpoint c = io::read_checkpoint(checkpoint);
  const std::string file = "checkpoint " + checkpoint.string();
  if (c.seed != run.scene.run.seed)
    throw std::invalid_argument(file + " was written with seed " + std::to_string(c.seed) + ", the scene has seed " +
                                std::to_string(run.scene.run.seed));
  const ParticleSet& have = run.sim->particles();
  const ParticleSet& got = c.state.particles;
  if (got.size() != have.size())
    throw std::invalid_argument(file + " holds " + std::to_string(got.size()) + " particles, the scene " +
                                std::to_string(have.size()));
  for (std::size_t i = 0; i < have.size(); ++i)
    if (got.id[i] != have.id[i] || got.kind[i] != have.kind[i])
      throw std::invalid_argument(file + " holds other particles than the scene: slot " + std::to_string(i) +
                                  " is particle " + std::to_string(got.id[i]) +
                                  (got.kind[i] == Kind::fluid ? " (fluid)" : " (solid)") + ", the scene's is " +
                                  std::to_string(have.id[i]) + (have.kind[i] == Kind::fluid ? " (fluid)" : " (solid)"));
  run.sim->restore(std::move(c.state), std::move(c.list_anchor));
  run.resumed_from = checkpoint;
}

io::Provenance provenance(const Run& run, const std::string& scene_file, const std::string& command,
                          const std::string& started) {
  io::Provenance p;
  p.version = io::build_version();
  p.build_type = io::build_description();
  p.backend = to_string(run.backend);
  p.threads = run.sim->backend().threads();
  p.scene_file = scene_file;
  p.seed = run.scene.run.seed;
  p.command = command;
  p.started = started;
  return p;
}

Simulation::Outcome execute(Run& run, const std::filesystem::path& dir, const io::Provenance& prov,
                            const std::vector<Observer*>& observers, const std::atomic<bool>* stop) {
  io::RunOutput out(dir, run.scene, prov, run.resumed());
  std::vector<Observer*> all{&out};
  all.insert(all.end(), observers.begin(), observers.end());
  return run.sim->run(all, stop);
}

}  // namespace pfsph::runs
