// What the density's maxima say about a series along its path: at evenly spaced times, whether
// each interpolated atom has its nucleus (one density maximum within near_bohr), and maxima away
// from every atom (ghost nuclei, what a crossfade of moving atoms shows). Used by the tests and
// by hvcast-bench series.
#pragma once

#include "core/series/field_series.h"

namespace hvc {

struct PathMaxima {
  int samples = 0;
  int heavy_wrong = 0;       // heavy atoms (Z > 1) without exactly one maximum near them
  int hydrogen_missing = 0;  // hydrogens with no maximum near them
  int ghosts = 0;            // maxima farther than near_bohr from every atom
  double worst_heavy_bohr = 0, worst_hydrogen_bohr = 0;  // nearest maximum, over samples
};

StatusOr<PathMaxima> maxima_along_path(const FieldSeries& series, TimeInterpolation how,
                                       int samples = 101, double near_bohr = 0.4);

}  // namespace hvc
