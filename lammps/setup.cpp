#include "lammps/setup.hpp"

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "model/params.hpp"
#include "runs/lammps_export.hpp"

namespace pfsph::lammps {

PairSetup make_setup(const std::string& scene_file) {
  const io::Scene scene = io::load_scene(scene_file);
  runs::check_lammps_export(scene.run, "scene " + scene_file);
  const RunConfig& run = scene.run;
  return PairSetup{run, run_kernel(run), run_eos(run), model::gravity_vector(run.params.g, run.params.alpha_deg)};
}

}  // namespace pfsph::lammps
