#include "core/chem/atom_centres.h"

#include <algorithm>
#include <cmath>

namespace hvc {
namespace {

// Vertex of the parabola through (-1, a), (0, b), (1, c), clamped to half a voxel.
double parabola_offset(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

double safe_log(double v) { return std::log(std::max(v, 1e-300)); }

// One Newton step on ln(density) from voxel (i, j, k), with the gradient and the full Hessian
// from central differences (the mixed terms from the four diagonal neighbours in each plane).
// Exact for a Gaussian peak on any grid, skewed ones included. Where the Hessian is not that of
// a maximum or the step leaves the voxel, a parabola per axis.
Vec3d newton_offset(const ScalarField& f, int i, int j, int k) {
  auto l = [&](int di, int dj, int dk) { return safe_log(f.at(i + di, j + dj, k + dk)); };
  const int e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double c = l(0, 0, 0);
  double g[3], h[3][3];
  for (int a = 0; a < 3; ++a) {
    const double plus = l(e[a][0], e[a][1], e[a][2]), minus = l(-e[a][0], -e[a][1], -e[a][2]);
    g[a] = 0.5 * (plus - minus);
    h[a][a] = plus - 2.0 * c + minus;
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      auto at = [&](int sa, int sb) {
        return l(sa * e[a][0] + sb * e[b][0], sa * e[a][1] + sb * e[b][1],
                 sa * e[a][2] + sb * e[b][2]);
      };
      h[a][b] = h[b][a] = 0.25 * (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1));
    }
  }
  const Mat3d hm = {
      {{h[0][0], h[0][1], h[0][2]}, {h[1][0], h[1][1], h[1][2]}, {h[2][0], h[2][1], h[2][2]}}};
  const double m1 = h[0][0], m2 = h[0][0] * h[1][1] - h[0][1] * h[1][0], m3 = determinant(hm);
  if (m1 < 0.0 && m2 > 0.0 && m3 < 0.0) {  // negative definite: a maximum
    const Vec3d step = inverse(hm) * Vec3d{-g[0], -g[1], -g[2]};
    if (std::fabs(step.x) <= 1.0 && std::fabs(step.y) <= 1.0 && std::fabs(step.z) <= 1.0)
      return step;
  }
  return {parabola_offset(l(-1, 0, 0), c, l(1, 0, 0)), parabola_offset(l(0, -1, 0), c, l(0, 1, 0)),
          parabola_offset(l(0, 0, -1), c, l(0, 0, 1))};
}

}  // namespace

std::vector<DensityMaximum> find_density_maxima(const ScalarField& density,
                                                const AtomCentreOptions& options) {
  const GridDims d = density.grid.dims;
  std::vector<DensityMaximum> found;
  for (int k = 1; k + 1 < d.nz; ++k) {
    for (int j = 1; j + 1 < d.ny; ++j) {
      for (int i = 1; i + 1 < d.nx; ++i) {
        const double v = density.at(i, j, k);
        if (!(v >= options.min_density)) continue;
        // A maximum beats the neighbours before it in index order and is not beaten by the ones
        // after it, so a plateau of two equal voxels yields exactly one maximum.
        bool is_max = true;
        for (int dk = -1; dk <= 1 && is_max; ++dk) {
          for (int dj = -1; dj <= 1 && is_max; ++dj) {
            for (int di = -1; di <= 1 && is_max; ++di) {
              const int order = di + 3 * (dj + 3 * dk);
              if (order == 0) continue;
              const double n = density.at(i + di, j + dj, k + dk);
              is_max = order < 0 ? v > n : v >= n;
            }
          }
        }
        if (!is_max) continue;
        const Vec3d ijk = Vec3d{double(i), double(j), double(k)} + newton_offset(density, i, j, k);
        found.push_back({density.grid.geometry.world_from_index(ijk), v});
      }
    }
  }
  std::sort(found.begin(), found.end(),
            [](const DensityMaximum& a, const DensityMaximum& b) { return a.density > b.density; });
  return found;
}

}  // namespace hvc
