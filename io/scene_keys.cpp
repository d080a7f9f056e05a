// The table of every scene key. It validates scene files (scene.cpp rejects keys not listed here for
// their section) and generates docs/scene-keys.md, so the documentation cannot drift from the parser.
#include <sstream>

#include "io/scene.hpp"

namespace pfsph::io {

const std::vector<KeyDoc>& scene_keys() {
  static const std::vector<KeyDoc> keys = {
      // section, key, type, unit, default, source, meaning
      {"scene", "name", "string", "-", "file name", "-", "Name used in outputs and messages."},
      {"scene", "description", "string", "-", "\"\"", "-", "Free text, copied into provenance."},
      {"scene", "seed", "integer", "-", "1", "model.md §7", "Seed of the counter-based noise generator (Philox key)."},

      {"domain", "lo", "array of 3 numbers", "h", "required", "model.md §12a", "Lower corner of the box."},
      {"domain", "hi", "array of 3 numbers", "h", "required", "model.md §12a", "Upper corner of the box."},
      {"domain", "periodic", "array of 3 booleans", "-", "[false, false, false]", "model.md §12a",
       "Periodic (minimum image) or open (unbounded) per axis; a periodic axis must be at least 2h."},

      {"physics", "effects", "array of strings", "-", "required", "model.md §5",
       "Terms computed: pressure, viscosity, cohesion, adhesion, gravity, noise. Absent terms are not computed."},
      {"physics", "kernel", "string", "-", "\"exact\"", "model.md §2",
       "Kernel constant: exact 9/(40 pi) or literature 81/(359 pi)."},
      {"physics", "mass", "number", "m", "1", "model.md §1", "Particle mass (operator tests scale it as n0 dx^3)."},
      {"physics", "n0", "number", "m/h^3", "39.2", "model.md §1",
       "Reference density; sets the default lattice spacing."},
      {"physics", "s_ff", "number", "m h/t^2", "0.18", "model.md §6, §13", "Fluid-fluid interaction strength (eq. 3)."},
      {"physics", "s_sf", "number", "m h/t^2", "0", "model.md §6, §13", "Fluid-solid interaction strength (eq. 3)."},
      {"physics", "s_sf_ratio", "number", "-", "unset", "model.md §13",
       "s_sf as a ratio to s_ff (exclusive with s_sf)."},
      {"physics", "contact_angle", "number", "degree", "unset", "docs/verification.md (contact-angle)",
       "Wettability as a target static angle: s_sf/s_ff from the shipped calibration table (exclusive with s_sf, "
       "s_sf_ratio; the uncertainty is reported)."},
      {"physics", "viscosity", "number", "m/(h t)", "0.1", "model.md §5, §13", "Dynamic viscosity mu (eq. 2), >= 0."},
      {"physics", "gravity", "number", "h/t^2", "0", "model.md §8, §13", "Magnitude of g."},
      {"physics", "alpha", "number", "degree", "0", "model.md §8",
       "Plate inclination: g = |g| (sin a, 0, -cos a), +x downhill."},
      {"physics", "kT", "number", "m h^2/t^2", "0", "model.md §7", "Thermal energy kT* of the noise (eq. 16)."},
      {"physics", "wall_pressure", "string", "-", "\"mirror\"", "model.md §8",
       "Fluid-wall pressure: mirror (wall takes P_i, rho_i), conservative (wall adds no P_j/rho_j^2 term; "
       "energy-conserving) or summed (wall has its own density and EOS pressure; energy-conserving, used by the "
       "verification cases)."},
      {"physics", "wall_velocity", "string", "-", "\"wall\"", "model.md §8; docs/paper-departures.md E7",
       "Wall particle's velocity in the viscous and noise terms: wall (its prescribed velocity) or mirrored (2 v_wall "
       "- v_i: doubled fluid-wall friction, no-slip at the wall surface; used by the channel-flow cases)."},
      {"physics", "noise", "string", "-", "\"consistent\"", "model.md §7",
       "Noise variant: consistent (FDT with Morris) or paper (eq. 15-16 as printed)."},

      {"eos", "kind", "string", "-", "\"linear\"", "model.md §4", "Equation of state: linear or van_der_waals."},
      {"eos", "c0_sq", "number", "h^2/t^2", "1", "model.md §4", "Linear law: squared sound speed c0^2."},
      {"eos", "rho0", "number", "m/h^3", "n0 - 8.05 s_ff/c0^2 with cohesion, else n0", "model.md §4",
       "Density where P = 0; derived from the resolved s_ff unless set."},
      {"eos", "clamp", "boolean", "-", "true", "model.md §4", "Clamp P at >= 0."},
      {"eos", "kT", "number", "-", "1.6", "paper eq. 5", "van der Waals kT."},
      {"eos", "a", "number", "-", "3", "paper eq. 5", "van der Waals a."},
      {"eos", "b", "number", "-", "1/3", "paper eq. 5", "van der Waals b."},
      {"eos", "rho_s", "number", "m/h^3", "rho0/2.306 (P(rho0) = 0)", "model.md §4",
       "van der Waals density scale of the reduced density rho/rho_s; 1 is the paper's literal law (refused)."},

      {"integrator", "dt", "number", "t", "0.04", "model.md §9, §13", "Time step (adaptive: its upper limit)."},
      {"integrator", "adaptive", "boolean", "-", "false", "model.md §9",
       "dt = safety x min(stability bounds) each step."},
      {"integrator", "safety", "number", "-", "1", "model.md §9", "Factor on the bounds for the adaptive step."},
      {"integrator", "lambda", "number", "-", "0.5", "model.md §9", "Velocity prediction v~ = v + lambda dt a."},
      {"integrator", "force", "boolean", "-", "false", "model.md §9",
       "Run a fixed dt beyond the stability bounds anyway."},

      {"run", "steps", "integer", "-", "required unless end_time", "-", "Measured steps (after settling)."},
      {"run", "end_time", "number", "t", "unset", "-", "Run this long after settling instead of a step count."},
      {"run", "mach_warning", "number", "-", "0.1", "model.md §10", "Warn when max|v|/c exceeds this."},
      {"run", "mach_limit", "number", "-", "1", "model.md §10",
       "Stop (invariant violation) when max|v|/c exceeds this."},

      {"settle", "steps", "integer", "-", "0", "model.md §9", "Damped settling steps before the measured run."},
      {"settle", "damping", "number", "-", "0.02", "model.md §9",
       "During settling v <- (1 - damping) v after each step."},

      {"schedule", "parameter", "string", "-", "required", "model.md §9", "alpha, g, s_sf or kT."},
      {"schedule", "kind", "string", "-", "\"ramp\"", "model.md §9", "ramp (linear) or steps (increments)."},
      {"schedule", "clock", "string", "-", "\"step\"", "model.md §9", "Measure start/end/every in steps or in time."},
      {"schedule", "start", "number", "step or t", "0", "model.md §9", "When the schedule begins."},
      {"schedule", "end", "number", "step or t", "required for ramp", "model.md §9",
       "Ramp: when the value reaches `to`."},
      {"schedule", "from", "number", "unit of the parameter", "the parameter's value", "model.md §9",
       "Value at start."},
      {"schedule", "to", "number", "unit of the parameter", "required for ramp", "model.md §9",
       "Ramp: value at end (held after)."},
      {"schedule", "every", "number", "step or t", "required for steps", "model.md §9",
       "Steps: interval between increments."},
      {"schedule", "by", "number", "unit of the parameter", "required for steps", "model.md §9", "Steps: increment."},
      {"schedule", "limit", "number", "unit of the parameter", "unset", "model.md §9", "Steps: value not passed."},

      {"output", "every", "integer", "steps", "0 (first and last frame)", "-", "VTU frame cadence."},
      {"output", "series_every", "integer", "steps", "1", "-", "Time-series row cadence."},
      {"output", "vtu", "boolean", "-", "true", "-", "Write VTU frames and the PVD index."},
      {"output", "csv_particles", "boolean", "-", "false", "-", "Also write each frame's particles as CSV."},
      {"output", "checkpoint_every", "integer", "steps", "0 (end and signals only)", "model.md §9",
       "Checkpoint cadence."},

      {"particles", "type", "string", "-", "required", "model.md §1, §8", "block, drop, plate, film or csv."},
      {"particles.block", "kind", "string", "-", "\"fluid\"", "model.md §1", "fluid or solid."},
      {"particles.block", "lattice", "string", "-", "\"fcc\"", "model.md §1",
       "fcc (cube side 0.4673 h) or sc (0.2944 h)."},
      {"particles.block", "spacing", "number", "h", "from n0/mass", "model.md §1", "Lattice constant."},
      {"particles.block", "lo", "array of 3 numbers", "h", "required", "-", "Lower corner of the block."},
      {"particles.block", "hi", "array of 3 numbers", "h", "required", "-", "Upper corner of the block."},
      {"particles.block", "velocity", "array of 3 numbers", "h/t", "[0, 0, 0]", "-", "Initial velocity."},
      {"particles.drop", "lattice", "string", "-", "\"fcc\"", "model.md §1", "Lattice the sphere is cut from."},
      {"particles.drop", "spacing", "number", "h", "from n0/mass", "model.md §1", "Lattice constant."},
      {"particles.drop", "centre", "array of 3 numbers", "h", "required", "model.md §11", "Centre of the sphere."},
      {"particles.drop", "radius", "number", "h", "required", "model.md §11", "Radius of the sphere."},
      {"particles.drop", "velocity", "array of 3 numbers", "h/t", "[0, 0, 0]", "-", "Initial velocity."},
      {"particles.plate", "surface", "number", "h", "required", "model.md §8",
       "Height of the wall surface (half a layer beyond the outer solid layer)."},
      {"particles.plate", "side", "string", "-", "\"below\"", "model.md §8",
       "Solid below the surface (floor) or above it (fracture's upper wall)."},
      {"particles.plate", "layers", "integer", "-", "enough for >= 4 layers and >= h", "model.md §8", "Solid layers."},
      {"particles.plate", "lattice", "string", "-", "\"fcc\"", "model.md §1", "fcc or sc."},
      {"particles.plate", "spacing", "number", "h", "from n0/mass", "model.md §1", "Lattice constant."},
      {"particles.plate", "lo", "array of 2 numbers", "h", "domain x-y", "-", "x-y lower corner."},
      {"particles.plate", "hi", "array of 2 numbers", "h", "domain x-y", "-", "x-y upper corner."},
      {"particles.plate", "velocity", "array of 3 numbers", "h/t", "[0, 0, 0]", "model.md §8",
       "Prescribed wall velocity (rigid translation)."},
      {"particles.film", "surface", "number", "h", "required", "model.md §8",
       "Height of the wall surface the film lies on."},
      {"particles.film", "thickness", "number", "h", "required", "model.md §8, §11",
       "Film thickness (0.3-0.5 h in the paper)."},
      {"particles.film", "lattice", "string", "-", "\"fcc\"", "model.md §1", "fcc or sc."},
      {"particles.film", "spacing", "number", "h", "from n0/mass", "model.md §1", "Lattice constant."},
      {"particles.film", "lo", "array of 2 numbers", "h", "domain x-y", "-", "x-y lower corner."},
      {"particles.film", "hi", "array of 2 numbers", "h", "domain x-y", "-", "x-y upper corner."},
      {"particles.csv", "file", "string", "-", "required", "-",
       "CSV with a header naming x, y, z and optionally kind (fluid/solid or 0/1), vx, vy, vz; path relative to the "
       "scene."},
      {"particles.csv", "kind", "string", "-", "\"fluid\"", "-", "Kind for rows without a kind column."},
  };
  return keys;
}

std::string scene_keys_markdown() {
  std::ostringstream s;
  s << "# Scene keys\n\n"
    << "Generated by `pfsph keys` from the table that also validates scene files (`io/scene_keys.cpp`); do not edit by "
       "hand.\n"
    << "A scene is a TOML file. Sections `[scene]`, `[domain]`, `[physics]`, `[eos]`, `[integrator]`, `[run]`,\n"
    << "`[settle]`, `[output]`; arrays of tables `[[schedule]]` and `[[particles]]` (whose keys depend on `type`).\n"
    << "An unknown key or section is an error. Units: h (kernel support), m (particle mass), t (model time),\n"
    << "see docs/units.md. `--set section.key=value` overrides a key (`particles.N.key` for the N-th generator).\n";
  std::string section;
  for (const auto& k : scene_keys()) {
    if (k.section != section) {
      section = k.section;
      s << "\n## `" << section << "`\n\n| key | type | unit | default | from | meaning |\n|---|---|---|---|---|---|\n";
    }
    s << "| `" << k.key << "` | " << k.type << " | " << k.unit << " | " << k.default_value << " | " << k.source << " | "
      << k.meaning << " |\n";
  }
  return s.str();
}

}  // namespace pfsph::io
