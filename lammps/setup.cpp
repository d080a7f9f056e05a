#include "lammps/setup.hpp"

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "model/params.hpp"
#include "runs/lammps_export.hpp"

namespace pfsph::lammps {

PairSetup make_setup(const std::string& scene_file) { return make_setup(io::load_scene(scene_file), scene_file); }

PairSetup make_setup(const io::Scene& scene, const std::string& what) {
  runs::check_lammps_export(scene.run, "scene " + what);
  const RunConfig& run = scene.run;
  return PairSetup{run, run_kernel(run), run_eos(run), model::gravity_vector(run.params.g, run.params.alpha_deg)};
}

}  // namespace pfsph::lammps
