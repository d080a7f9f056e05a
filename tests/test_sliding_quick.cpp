// The quick sliding-drop case (CTest label `sliding`): sweeps/sliding-quick.toml through the sweep
// engine that `pfsph sweep` runs. A drop of R = 2 h (mu = 1, s_sf/s_ff = 0.5) settled on a level plate
// and released at 45 and 90 degrees must
//   - accelerate: its centre's velocity over the first tenth of the record is below the steady
//     velocity by more than 3 standard uncertainties of the latter (it starts at rest);
//   - reach a steady speed: fit_steady finds a steady interval (the velocity changes by less than
//     10 % across it), not pinned;
//   - order Ca correctly: Ca(90) > Ca(45) by more than 3 combined standard uncertainties (Podgorski:
//     Ca grows with Bo sin(alpha), here by a factor sin 90 / sin 45 = 1.41 in Bo sin(alpha); sigma's
//     systematic is common to both and cancels in the comparison, so only the velocities' errors count).
#define BOOST_TEST_MODULE sliding_quick
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sliding/sweep.hpp"

using namespace pfsph::sliding;
namespace fs = std::filesystem;

BOOST_AUTO_TEST_CASE(a_drop_on_45_and_90_degree_plates) {
  const SweepSpec s = load_sweep(fs::path(PFSPH_SOURCE_DIR) / "sweeps" / "sliding-quick.toml");
  const fs::path out = fs::temp_directory_path() / "pfsph-sliding-quick";
  fs::remove_all(out);
  RunOptions o;
  o.command = "test_sliding_quick";
  o.log = [](const std::string& m) { std::cerr << m << std::endl; };
  const SweepSummary sum = run_sweep(s, out, o, std::cerr);
  BOOST_TEST_REQUIRE(sum.done == 2u);
  nlohmann::json r[2];
  for (int k = 0; k < 2; ++k) {
    std::ifstream in(out / "runs" / s.runs[k].id / "result.json");
    r[k] = nlohmann::json::parse(in);
    BOOST_TEST_MESSAGE(s.runs[k].id << ": " << r[k].dump());
  }
  BOOST_TEST(r[0]["alpha"].get<double>() == 45.0);
  BOOST_TEST(r[1]["alpha"].get<double>() == 90.0);
  for (const auto& j : r) {
    const double v = j["v"], u = j["u_v"], early = j["v_early"];
    BOOST_TEST(j["steady"].get<bool>(), "steady interval found (verdict " << j["verdict"] << ")");
    BOOST_TEST(!j["pinned"].get<bool>());
    BOOST_TEST(u > 0.0);
    BOOST_TEST(early < v - 3.0 * u, "accelerated from rest: early " << early << " against " << v << " ± " << u);
  }
  const double v45 = r[0]["v"], u45 = r[0]["u_v"], v90 = r[1]["v"], u90 = r[1]["u_v"];
  const double ca45 = r[0]["Ca"], ca90 = r[1]["Ca"];
  // Ca = mu v / sigma with the same mu and sigma: the order and its significance are the velocities'
  BOOST_TEST(ca90 > ca45);
  BOOST_TEST(v90 - v45 > 3.0 * std::hypot(u45, u90),
             "v(90) = " << v90 << " ± " << u90 << ", v(45) = " << v45 << " ± " << u45);
}
