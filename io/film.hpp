// The lattice layers a film generator fills (io/generators.cpp), shared with what measures a film's runs
// (sliding/sweep.cpp: the drop's body is cut half an h above the film's layers).
#pragma once
#include <string>

namespace pfsph::io {

/// A film's lattice layers, sites at (k + 1/2) d above its surface (d the layer spacing).
/// fill = "layers": every site below surface + thickness, `full` = `slab` of them, `part` = 0.
/// fill = "volume": the mean thickness (the volume at the rest density over the area; a whole layer holds d
/// of it: fcc (100) layers 2/a^2 sites at a/2 apart, sc 1/a^2 at a) is `full` whole layers and a fraction
/// `part` of the next layer's sites; `slab` layers are generated in all.
/// Throws SceneError beyond 10^6 layers (before any integer cast).
struct FilmLayers {
  int full = 0, slab = 0;
  double part = 0.0;
};
FilmLayers film_layers(double thickness, double layer, const std::string& fill);

}  // namespace pfsph::io
