#include "io/run_output.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <optional>
#include <regex>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/scene_diff.hpp"
#include "pfsph_version.hpp"

namespace pfsph::io {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return s.str();
}

namespace fs = std::filesystem;

std::string build_version() { return PFSPH_GIT_DESCRIBE; }
std::string build_description() { return std::string(PFSPH_BUILD_TYPE) + ", " + PFSPH_COMPILER; }

std::string one_line(const std::string& text) {
  std::string r;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", u);
      r += buf;
    } else {
      r += c;
    }
  }
  return r;
}

std::string Provenance::text() const {
  // the names and the command line a user typed, one line each (a newline in an argument would start a
  // line of its own, outside the comment, in run.toml and series.csv)
  std::ostringstream s;
  s << "pfsph version: " << version << "\nbuild: " << build_type << "\nbackend: " << backend << "\nthreads: " << threads
    << "\nscene: " << one_line(scene_file) << "\nseed: " << seed << "\ncommand: " << one_line(command)
    << "\nstarted (UTC): " << started << "\n";
  if (!run_id.empty()) s << "run id: " << run_id << "\n";
  if (!restarted_from.empty()) s << "restarted from: " << one_line(restarted_from) << "\n";
  for (const auto& c : changes) s << "changed at this restart: " << c.text() << "\n";
  return s.str();
}

namespace {

std::string frame_name(std::uint64_t step) {
  char b[32];
  std::snprintf(b, sizeof b, "frame_%09llu", static_cast<unsigned long long>(step));
  return b;
}

const char* kSeriesHeader =
    "step,time,dt,phase,E_kin,E_int,E_pair,E_grav,E_total,px,py,pz,com_x,com_y,com_z,front,rho_min,rho_max,"
    "max_speed,mach,alpha,g,s_sf,kT";

/// Every line of `text` as a comment ("# " before it).
std::string commented(const std::string& text) {
  std::istringstream h(text);
  std::string out;
  for (std::string l; std::getline(h, l);) out += "# " + l + "\n";
  return out;
}

/// A record line "# restart at step K ..." of a restart before `step` (one at or after it belongs to a
/// segment that a restart from `step` abandons).
bool restart_before(const std::string& line, std::uint64_t step) {
  std::uint64_t k = 0;
  return static_cast<bool>(std::istringstream(line.substr(18)) >> k) && k < step;
}

}  // namespace

RunOutput::RunOutput(fs::path dir, const Scene& scene, Provenance prov, FolderMode mode)
    : dir_(std::move(dir)), scene_(scene), prov_(std::move(prov)), mode_(mode) {}

std::string RunOutput::header() const { return prov_.text(); }

void RunOutput::claim_folder(const Simulation& sim) {
  fs::create_directories(dir_);
  lock_ = std::make_unique<FolderLock>(run_lock_file(dir_));
  if (!lock_->held())
    throw std::invalid_argument("output folder " + dir_.string() +
                                " is in use by another pfsph process (it holds run.lock); wait for it to end or "
                                "choose another --output");
  const std::string refuse = "output folder " + dir_.string() + " holds ";
  if (holds_run(dir_)) {
    // Which run is in the folder: run.toml says, else its checkpoint (run.toml is written first).
    std::string recorded, from = (dir_ / "run.toml").string();
    if (fs::exists(dir_ / "run.toml")) {
      std::ifstream in(dir_ / "run.toml");
      recorded.assign(std::istreambuf_iterator<char>(in), {});
    } else if (fs::exists(dir_ / "checkpoint.pfc")) {
      from = (dir_ / "checkpoint.pfc").string();
      try {
        recorded = read_checkpoint(dir_ / "checkpoint.pfc").scene;
      } catch (const std::exception&) {  // unreadable: a run whose scene is not recorded
      }
    }
    if (mode_.restarted) {
      // the checkpoint's run, whatever its restarts changed on purpose, is the one with its run id (a
      // folder written before run ids existed records none: it is taken as the checkpoint's)
      const std::string id = run_id_in(recorded);
      if (!id.empty() && id != prov_.run_id) {
        if (!mode_.replace)
          throw std::invalid_argument(refuse + "another run (run id " + id + ", the checkpoint's is " + prov_.run_id +
                                      "); restart into that run's folder, or pass --force to replace it");
        clear_run_files(dir_);  // --force: the restarted run starts the folder afresh
      }
    } else {
      std::string differs;
      if (resolved_part(recorded).empty()) {
        differs = "a run whose scene is not recorded";
      } else {
        const auto changes = scene_changes(resolved_part(recorded), resolved_toml(scene_), from, "this scene");
        for (std::size_t i = 0; i < changes.size() && i < 3; ++i) differs += (i ? "; " : "") + changes[i].text();
        if (changes.size() > 3) differs += "; and " + std::to_string(changes.size() - 3) + " more";
        if (!differs.empty()) differs = "another run (" + differs + ")";
      }
      if (!differs.empty() && !mode_.replace)
        throw std::invalid_argument(refuse + differs + "; pass --force to replace it, or choose another --output");
      // the same run started again: a finished one is replaced (it would be written again bit for bit),
      // an unfinished one is the user's progress
      if (differs.empty() && !mode_.replace && fs::exists(dir_ / "checkpoint.pfc")) {
        std::optional<RunState> at;
        try {
          at = read_checkpoint(dir_ / "checkpoint.pfc").state;
        } catch (const std::exception&) {  // unreadable: nothing to continue from
        }
        if (at && at->step > 0 && !sim.done_at(*at))
          throw std::invalid_argument(refuse + "this run, unfinished at step " + std::to_string(at->step) +
                                      ": continue it with --restart " + (dir_ / "checkpoint.pfc").string() +
                                      ", or pass --force to start it again");
      }
      clear_run_files(dir_);  // nothing of the old run stays
    }
  }
  remove_stale_temporaries(dir_);  // under the lock no live process writes here: these are a killed one's
}

std::string RunOutput::restart_record(const Simulation& sim) const {
  std::string r = "restart at step " + std::to_string(sim.step_index()) + " from " + prov_.restarted_from + " (" +
                  prov_.started + "): " + prov_.command;
  for (const auto& c : prov_.changes) r += "; changed " + c.text();
  return one_line(r);
}

/// A restart: series.csv keeps the rows up to the checkpoint's step and continues after them, with a
/// comment row naming the restart; the frames after the checkpoint go; the PVD index lists the frames
/// that remain, once each.
void RunOutput::continue_series(const Simulation& sim) {
  const std::uint64_t step = sim.step_index();
  const fs::path series = dir_ / "series.csv";
  std::ostringstream kept;
  if (fs::exists(series)) {
    std::ifstream in(series);
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("# restart at step ", 0) == 0 && !restart_before(l, step)) continue;  // an abandoned segment's
      if (l.empty() || l[0] == '#' || l.rfind("step,", 0) == 0) {
        kept << l << "\n";
        continue;
      }
      const auto comma = l.find(',');
      std::uint64_t row = 0;
      if (comma == std::string::npos || !(std::istringstream(l.substr(0, comma)) >> row)) continue;  // a torn row
      if (row <= step) kept << l << "\n";
    }
  } else {
    kept << commented(header()) << kSeriesHeader << "\n";
  }
  kept << "# " << restart_record(sim) << "\n";
  write_atomically(series, [&](std::ostream& o) { o << kept.str(); });
  series_.open(series, std::ios::app);

  remove_frames_after(dir_, step);
  std::ifstream pv(dir_ / "particles.pvd");
  const std::regex re("timestep=\"([^\"]+)\" group=\"\" part=\"0\" file=\"(frames/frame_([0-9]+)\\.vtu)\"");
  for (std::string l; std::getline(pv, l);) {
    std::smatch m;
    if (!std::regex_search(l, m, re)) continue;
    const std::uint64_t s = std::stoull(m[3]);
    if (s > step || !fs::exists(dir_ / m[2].str())) continue;
    if (!pvd_.empty() && pvd_.back().file == m[2].str()) continue;
    pvd_.push_back({std::stod(m[1]), 0, m[2]});
    last_frame_step_ = s;
  }
  if (scene_.output.vtu || fs::exists(dir_ / "particles.pvd")) write_pvd_index();
  // a failure of the attempt this restart replaces is no longer the run's, unless the restart reads the
  // failure's own last good state (a next attempt may need it again)
  std::error_code ec;
  if (!fs::exists(dir_ / "last_good.pfc") || !fs::equivalent(prov_.restarted_from, dir_ / "last_good.pfc", ec))
    for (const char* f : {"last_good.pfc", "last_good.vtu", "last_good.csv", "failure.txt"}) fs::remove(dir_ / f, ec);
}

void RunOutput::on_start(const Simulation& sim) {
  claim_folder(sim);
  fs::create_directories(dir_ / "frames");
  if (scene_.output.csv_particles) fs::create_directories(dir_ / "csv");
  const auto& p = sim.particles();
  moving_.clear();
  static_solids_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i) && p.v[i].isZero(0.0))
      static_solids_.push_back(i);
    else
      moving_.push_back(i);
  }
  // run.toml: this process's provenance, the restarts before it (kept from the old run.toml), the scene
  std::vector<std::string> restarts;
  if (mode_.restarted && fs::exists(dir_ / "run.toml")) {
    std::ifstream in(dir_ / "run.toml");
    for (std::string l; std::getline(in, l);)
      if (l.rfind("# restart at step ", 0) == 0 && restart_before(l, sim.step_index())) restarts.push_back(l);
  }
  if (mode_.restarted) restarts.push_back("# " + restart_record(sim));
  write_atomically(dir_ / "run.toml", [&](std::ostream& o) {
    o << commented(header());
    for (const auto& r : restarts) o << r << "\n";
    for (const auto& w : scene_.warnings) o << "# warning: " << one_line(w) << "\n";
    o << resolved_toml(scene_);
  });
  if (scene_.output.vtu && !static_solids_.empty() && !fs::exists(dir_ / "frames" / "walls.vtu"))
    write_vtu(dir_ / "frames" / "walls.vtu", p, static_solids_, header() + "static walls");

  const fs::path series = dir_ / "series.csv";
  if (mode_.restarted) {
    continue_series(sim);
  } else {
    series_.open(series, std::ios::trunc);
    series_ << commented(header()) << kSeriesHeader << "\n";
    write_series_row(sim);
    write_frame(sim);
  }
  if (!series_) throw std::runtime_error("cannot write " + series.string());
}

void RunOutput::write_series_row(const Simulation& sim) {
  const Observables o = sim.observe();
  series_ << std::setprecision(12) << sim.step_index() << ',' << sim.time() << ',' << sim.dt() << ','
          << (sim.settling() ? "settle" : "run") << ',' << o.kinetic << ',' << o.internal << ',' << o.interaction << ','
          << o.gravitational << ',' << o.total << ',' << o.momentum[0] << ',' << o.momentum[1] << ',' << o.momentum[2]
          << ',' << o.com[0] << ',' << o.com[1] << ',' << o.com[2] << ',' << o.front << ',' << o.rho_min << ','
          << o.rho_max << ',' << o.max_speed << ',' << o.mach << ',' << sim.alpha_deg() << ',' << sim.effective_g()
          << ',' << sim.effective_s_sf() << ',' << sim.effective_kT()
          << '\n';  // 0 where the effect is off: the values that act, not the ones written in the scene
  series_.flush();
}

void RunOutput::write_frame(const Simulation& sim) {
  if (last_frame_step_ == sim.step_index()) return;
  last_frame_step_ = sim.step_index();
  const std::string name = frame_name(sim.step_index());
  const std::string comment =
      header() + "step: " + std::to_string(sim.step_index()) + "\ntime: " + std::to_string(sim.time());
  if (scene_.output.vtu) {
    write_vtu(dir_ / "frames" / (name + ".vtu"), sim.particles(), moving_, comment);
    pvd_.push_back({sim.time(), 0, "frames/" + name + ".vtu"});
    write_pvd_index();
  }
  if (scene_.output.csv_particles)
    write_atomically(dir_ / "csv" / (name + ".csv"),
                     [&](std::ostream& o) { write_particles_csv(o, sim.particles(), comment); });
}

void RunOutput::write_pvd_index() const {
  std::vector<PvdEntry> all;
  for (const auto& e : pvd_) {
    all.push_back(e);
    if (!static_solids_.empty()) all.push_back({e.time, 1, "frames/walls.vtu"});
  }
  write_pvd(dir_ / "particles.pvd", all);
}

void RunOutput::write_checkpoint_now(const Simulation& sim, const fs::path& path) const {
  Checkpoint c;
  c.state = sim.state();
  c.list_anchor = sim.backend().list_anchor();
  c.seed = sim.config().seed;
  c.scene = header() + resolved_toml(scene_);
  write_checkpoint(path, c);
}

void RunOutput::on_step(const Simulation& sim) {
  const auto s = sim.step_index();
  if (s % scene_.output.series_every == 0) write_series_row(sim);
  if (scene_.output.every > 0 && s % scene_.output.every == 0) write_frame(sim);
  if (scene_.output.checkpoint_every > 0 && s % scene_.output.checkpoint_every == 0)
    write_checkpoint_now(sim, checkpoint_path());
}

void RunOutput::on_finish(const Simulation& sim) {
  if (sim.step_index() % scene_.output.series_every != 0) write_series_row(sim);
  write_frame(sim);
  write_checkpoint_now(sim, checkpoint_path());
  series_.flush();
}

void RunOutput::on_abort(const Simulation& sim, const std::string& reason) {
  series_.flush();
  if (reason == "interrupted by a signal") {
    write_checkpoint_now(sim, checkpoint_path());
    return;
  }
  write_checkpoint_now(sim, dir_ / "last_good.pfc");
  write_vtu(dir_ / "last_good.vtu", sim.particles(), moving_, header() + "last good state before: " + reason);
  write_atomically(dir_ / "last_good.csv", [&](std::ostream& o) { write_particles_csv(o, sim.particles(), header()); });
  write_atomically(dir_ / "failure.txt", [&](std::ostream& o) {
    o << header() << "\n"
      << reason << "\nThe last good state (step " << sim.step_index()
      << ") is in last_good.pfc (restartable with --restart), "
      << "last_good.vtu and last_good.csv.\n";
  });
  wrote_last_good_ = true;
}

}  // namespace pfsph::io
