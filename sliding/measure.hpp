// Measurements of a drop sliding down an inclined plate (issue 7; docs/reports/sliding-drops.md): the drop's
// body, its front and centre along the downhill direction +x; the steady interval of the front's
// motion and the velocity fitted over it; the drop's footprint and shape class; the fluid it left
// behind as a trailing film. Each is tested on synthetic particle sets and series of known answer
// (tests/test_sliding.cpp).
//
// Plate coordinates (model.md §8): the wall surface is z = `surface`, downhill is +x, x and y are
// periodic. All lengths in h, times in t.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "model/box.hpp"

namespace pfsph::sliding {

struct Geometry {
  model::Box box;
  double surface = 0.0;   ///< wall surface height
  double film = 0.0;      ///< thickness of a prewetting film on the plate (0: dry plate)
  double body_cut = 0.5;  ///< the body is the fluid higher than surface + film + body_cut
  double rim = 1.0;       ///< fluid below the cut within this horizontal distance of the body is the drop's rim
  double mass = 1.0;
  double body_height() const { return surface + film + body_cut; }
};

/// A prewetting film's state, from one particle set (a film alone on the plate: every fluid particle is
/// the film's). The plate is cut into columns of about `column` h on a side (a whole number per periodic
/// length); a column's thickness is the volume of its fluid, sum m / rho_i, over its area.
/// Definitions (not fitted; docs/reports/prewetted-drops.md): a column is a **hole** when it holds less
/// than a quarter of the mean thickness (at 0.19 h and 1 h^2 columns: under 2 of its ~7 particles), a
/// **bead** when it holds more than three times the mean (fluid gathered to a droplet); the film is
/// **stable** when at most 5 % of its columns are holes and none is a bead. A film that dewets opens
/// holes and gathers beads; one that only rearranges its partial layer does neither.
struct FilmState {
  double mean = 0.0;      ///< h: the fluid's volume over the plate's area
  double coverage = 0.0;  ///< fraction of columns holding any fluid
  double holes = 0.0;     ///< fraction of columns below a quarter of the mean
  double spread = 0.0;    ///< standard deviation of the column thicknesses over the mean
  double thickest = 0.0;  ///< the thickest column over the mean
  double top = 0.0;       ///< h: the highest fluid particle above the surface
  std::size_t columns = 0, fluid = 0;
  bool stable() const { return holes <= 0.05 && thickest <= 3.0; }
};
FilmState analyse_film(const ParticleSet& p, const Geometry& g, double column = 1.0);

/// The drop's body along x: every fluid particle above Geometry::body_height() (the cut keeps film
/// and trailing-film particles out), by minimum image about `ref` (an unwrapped x), so that the
/// periodic boundary does not move it. `ref` is replaced by the new centre (track it from sample to sample: the drop
/// moves far less than half the cell between samples).
struct BodySample {
  double front = 0.0, com = 0.0, rear = 0.0;  ///< unwrapped x: largest, mean, smallest
  std::size_t count = 0;
};
/// A drop is **absorbed** when its body holds fewer than this many particles: it has spread into a film (its
/// own, or the prewetting film) and there is no drop left to track or measure (analyse_footprint needs as many).
constexpr std::size_t kMinBody = 4;
/// The number of fluid particles above Geometry::body_height().
std::size_t body_count(const ParticleSet& p, const Geometry& g);
BodySample measure_body(const ParticleSet& p, const Geometry& g, double& ref);

/// Mean of positions on a periodic axis of length L starting at lo (the circular mean; the plain mean
/// when the axis is not periodic). Throws std::invalid_argument for no values.
double periodic_mean(const std::vector<double>& x, double lo, double L, bool periodic);

/// The steady interval of a front series x(t) and the velocity fitted over it.
///
/// Definition: for candidate starts t_k on a grid of 1/20 of the record, a quadratic
/// x = a + b s + c s^2 (s = t - t_k) is fitted to the body's centre over [t_k, t_end] (a mean over the
/// body's particles: the front is one particle's position, noisy at the lattice scale, and would hide
/// any acceleration of a slow drop in its noise); the interval is steady when the
/// velocity change it implies across the interval, |2 c (t_end - t_k)|, plus twice that change's fit
/// uncertainty, is below `tolerance` of the mean velocity there, and the front keeps pace with the
/// centre (their velocities differ, plus twice the front's slope error, by less than `tolerance` of
/// it: the drop's shape is steady too). Steadiness must be shown: noise does not pass for lack of
/// evidence. The earliest such t_k (the longest
/// steady interval, at least `min_fraction` of the record) is taken. The velocity is the slope of a
/// straight line fitted over it; its uncertainty is the spread of the slopes of 4 blocks of the
/// interval (standard error of their mean), combined with half the difference between the front's
/// and the centre's velocity (a shape change inside the interval).
/// Pinned: the centre moved less than `pinned_travel` over the record's second half (the first holds
/// the drop's lean downhill after the release, a few tenths of h even for a drop that then stops). The early velocity
/// is the slope of the centre over the record's first `early_fraction` (the drop starts at rest: it must be slower; the
/// centre, not the front, which jumps ahead as the released drop leans downhill).
struct SteadyOptions {
  double tolerance = 0.1;
  double min_fraction = 0.25;
  double early_fraction = 0.1;
  double pinned_travel = 0.05;  ///< h: 1/6 of the lattice spacing (0.33 h); 3e-4 h/t over a 320 t record
  std::size_t min_samples = 20;
};
struct SteadyFit {
  bool pinned = false, steady = false;
  double t_start = 0.0, t_end = 0.0;
  /// front velocity over the steady interval and its uncertainty (no steady interval: over the last
  /// min_fraction of the record, reported but not steady)
  double v = 0.0, u_v = 0.0;
  double v_com = 0.0;    ///< the centre's over the same interval
  double v_early = 0.0;  ///< the centre's velocity over the first early_fraction of the record
  double change = 0.0;   ///< relative velocity change across the chosen (or last tried) interval
  std::size_t samples = 0;
  /// "steady", "pinned", "accelerating" (no interval qualified), "not sliding" (none qualified and the
  /// last part's velocity is not downhill: a drop reshaping in place), "too short"
  std::string verdict;
};
SteadyFit fit_steady(const std::vector<double>& t, const std::vector<double>& front, const std::vector<double>& com,
                     const SteadyOptions& o = {});

/// Straight-line least squares y = a + b x (unweighted); returns {a, b}.
std::pair<double, double> line_fit(const double* x, const double* y, std::size_t n);

enum class ShapeClass { rounded, cornered, rivulet };
const char* to_string(ShapeClass c);

/// The drop's footprint and the fluid left behind, from one state.
///
/// The drop is the body plus its rim (fluid below the cut within Geometry::rim of a body particle,
/// horizontally); on a prewetted plate only the body (the rim would take in the film). Lengths along
/// x and y are extents of the drop's particles by minimum image about the body's centre.
/// Shape class (definitions, not fitted): rivulet when the footprint is at least twice as long as
/// wide (aspect >= 2: a drop drawn into a tail); otherwise cornered when its width a quarter of its
/// length from the rear is below 0.7 of its largest width (an elliptic footprint has 0.866 there at any
/// aspect, a footprint whose rear half is a triangle 0.5); otherwise rounded. Widths are y-extents in
/// slabs of 0.5 h along x.
/// Trailing film (dry plate): every fluid particle outside the drop; its volume N m / rho_bulk, rho_bulk
/// the median density of the body; its thickness that volume over the area of the 0.5 h columns it
/// occupies. Coverage: the fraction of the plate's 0.5 h columns holding fluid below the cut.
struct Footprint {
  double length = 0.0, width = 0.0, aspect = 0.0;
  double rear_width = 0.0;  ///< width at a quarter of the length from the rear / largest width
  double tail = 0.0;        ///< from the rear to the widest slab, h
  ShapeClass shape = ShapeClass::rounded;
  std::size_t fluid = 0, body = 0, drop = 0, left = 0;  ///< left: fluid outside the drop
  double rho_bulk = 0.0;
  double drop_volume = 0.0, left_volume = 0.0, left_thickness = 0.0;
  double coverage = 0.0;
  /// the drop reaches across a periodic axis of the cell (its extent there is within 0.5 h of the
  /// period): it touches its own image and is a band, not a drop; its shape and speed are the cell's
  bool spans_cell = false;
  double com_x = 0.0, com_y = 0.0;  ///< the body's centre (wrapped)
  std::vector<int> part;            ///< per fluid particle in slot order: 2 body, 1 rim, 0 left
};
Footprint analyse_footprint(const ParticleSet& p, const Geometry& g);

}  // namespace pfsph::sliding
