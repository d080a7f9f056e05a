// Entry points of the fuzz targets (fuzz/README.md): the scene parser (its text and its --set path), the CSV
// particle reader, the checkpoint reader, the sweep file, the LAMMPS export and pfsph-lammps's scene, each fed
// arbitrary bytes. Every input must either be accepted or be
// refused with a std::exception carrying a message; anything else (a crash, a hang, a sanitizer report, an exception
// without a message) is a bug. The same functions drive libFuzzer (fuzz/fuzz_main.cpp, clang) and the
// regression test over the kept corpus and crashers (tests/test_fuzz_corpus.cpp, any compiler).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace pfsph::fuzz {

struct Outcome {
  bool accepted = false;
  std::string message;         ///< the refusal's message ("" when accepted)
  bool empty_message = false;  ///< refused with an exception whose what() is empty: a bug
  std::string bug;             ///< a property the target checks on accepted input broke: a bug
};

/// io::parse_scene on the bytes as scene text; an accepted scene is also built into particles when it
/// asks for at most kMaxBuild of them (io::build_particles), so the generators are fuzzed too, unless
/// it names a CSV file (reading arbitrary paths such as /dev/zero is not the parser's job; the CSV
/// reader is its own target).
Outcome scene(const std::uint8_t* data, std::size_t size);
/// io::parse_scene with --set overrides taken from the bytes: each line is one `key=value` argument, applied
/// to a built-in base scene (a small drop on a plate), or to the scene text after a line `---` when the
/// bytes hold one. Accepted scenes are built as by scene().
Outcome scene_set(const std::uint8_t* data, std::size_t size);
/// The comparison a restart makes between the scene a checkpoint records and the scene it is continued
/// with (io::scene_changes, runs::resume): the bytes are --set lines as for scene_set(); the base scene
/// stands for the checkpoint's run, the overridden one for the restart's. On accepted scenes it checks
/// (Outcome::bug) that a scene differs from itself in nothing, that the comparison is symmetric (the
/// same keys, before and after swapped), that it names only keys of either scene, that the changes a
/// restart refuses are the non-free ones among them, and that a resolved scene read back as a scene
/// resolves to the same values (else a restart would refuse its own run).
Outcome restart(const std::uint8_t* data, std::size_t size);
/// io::parse_particles_csv on the bytes.
Outcome csv(const std::uint8_t* data, std::size_t size);
/// io::read_checkpoint on the bytes written to a temporary file.
Outcome checkpoint(const std::uint8_t* data, std::size_t size);
/// sliding::parse_sweep on the bytes as a sweep file in sweeps/ of the source tree (so `base =
/// "base/....toml"` names a shipped base scene), expanding at most 24 runs (each reads its base scene). On an accepted
/// sweep it checks that every run's resolved scene reads back as itself (what a run folder's spec.toml and the restart
/// compare) and that the run ids are distinct.
Outcome sweep(const std::uint8_t* data, std::size_t size);
/// runs::export_lammps into a fresh temporary folder, of the built-in LAMMPS-ready scene (a small drop on
/// a plate) with the bytes' --set lines, or of the scene after `---` (at most 6,000 particles, no CSV file).
/// On an accepted export it checks that the written scene.toml reads back as the resolved scene, that
/// in.lammps runs the returned number of steps, and that a second export into the folder is accepted
/// (the same export) and leaves the files as they were.
Outcome lammps_export(const std::uint8_t* data, std::size_t size);
/// What pfsph-lammps reads itself: its scene.toml (lammps::make_setup on the bytes as scene text: the
/// scene parser, then the checks of what LAMMPS cannot run as pfsph does).
Outcome lammps_input(const std::uint8_t* data, std::size_t size);

}  // namespace pfsph::fuzz
