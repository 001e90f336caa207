#include "core/series/path_maxima.h"

#include <algorithm>

#include "core/chem/atom_centres.h"

namespace hvc {

StatusOr<PathMaxima> maxima_along_path(const FieldSeries& series, TimeInterpolation how,
                                       int samples, double near_bohr) {
  PathMaxima r;
  for (int i = 0; i < samples; ++i, ++r.samples) {
    const double t = samples > 1 ? double(i) / double(samples - 1) : 0.0;
    HVC_ASSIGN_OR_RETURN(const ScalarField density, series.density_at(t, how));
    HVC_ASSIGN_OR_RETURN(const std::vector<Atom> atoms, series.atoms_at(t));
    const auto maxima = find_density_maxima(density);
    for (const auto& m : maxima) {
      double nearest = 1e300;
      for (const Atom& a : atoms) nearest = std::min(nearest, length(m.pos_bohr - a.pos_bohr));
      if (nearest > near_bohr) ++r.ghosts;
    }
    for (const Atom& a : atoms) {
      int near = 0;
      double nearest = 1e300;
      for (const auto& m : maxima) {
        const double d = length(m.pos_bohr - a.pos_bohr);
        near += d <= near_bohr;
        nearest = std::min(nearest, d);
      }
      if (a.z == 1) {
        if (near == 0)
          ++r.hydrogen_missing;
        else
          r.worst_hydrogen_bohr = std::max(r.worst_hydrogen_bohr, nearest);
      } else {
        if (near != 1) ++r.heavy_wrong;
        r.worst_heavy_bohr = std::max(r.worst_heavy_bohr, nearest);
      }
    }
  }
  return r;
}

}  // namespace hvc
