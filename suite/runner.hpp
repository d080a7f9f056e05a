// What the cases share: a simulation built from a scene's TOML text (the same parser and checks as
// `pfsph run`), stepping with a measurement callback, and CSV tables with provenance.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "io/scene.hpp"
#include "suite/case.hpp"

namespace pfsph::verify {

/// The wall treatment of every verification case with walls: `summed` (the wall's own density and
/// EOS pressure, model/params.hpp), not model.md §8's mirror. Measured (docs/paper-departures.md E1,
/// E2): the mirror injects energy into resting drops (Mach 0.1-0.2 in a drop that should be still)
/// and let fluid into the wall's top layer at s_sf >= 0.65 s_ff in the contact-angle trials; the
/// conservative option keeps energy but lets fluid in too; summed conserves energy to second order
/// (tests/test_walls.cpp) and held drops at s_sf = 0.8 and 0.95 s_ff.
inline constexpr const char* kWallPressure = "summed";

/// fcc cube side at n0 = 39.2, m = 1 (model.md §1): 0.467295 h.
double fcc_cell();

struct Run {
  io::Scene scene;
  std::unique_ptr<Simulation> sim;
  double mass() const { return scene.run.params.mass; }
};

/// Parses `toml` (named `name` in messages), builds the particles and an initialised simulation on
/// the context's backend (or `backend`). Scene warnings go to the context's log. `edit`, when given,
/// changes the generated particles before the simulation is built (a prescribed initial field).
Run start_run(const std::string& toml, const std::string& name, const Context& ctx,
              std::optional<BackendKind> backend = {}, const std::function<void(ParticleSet&)>& edit = {});

/// Steps until the simulation is done (settling included), calling `sample` after every `every`-th
/// step (and never during settling unless `during_settle`).
void run_sampling(Simulation& sim, std::uint64_t every, const std::function<void(const Simulation&)>& sample,
                  bool during_settle = false);

/// A CSV table: '#' provenance lines, a header, one row per record. Written atomically.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
  /// Writes ctx.out / file and records it in r.data_files.
  void write(const Context& ctx, CaseResult& r, const std::string& file, const std::string& comment = "") const;
};

/// A result named `name` in the context's mode (the driver times the case).
CaseResult start_case(const Context& ctx, const char* name);

/// A number for scene text: round-trip precision (17 digits), always a TOML float.
std::string toml(double v);
/// A number for labels and messages: 6 significant digits.
std::string fmt(double v);

}  // namespace pfsph::verify
