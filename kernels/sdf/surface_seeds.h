// Seeds of the signed distance transform: voxels next to the isosurface (on either side, so the
// surface is bracketed) and, for each, an estimate of the nearest surface point. The estimate is
// one Newton step on g = ln(f / iso) (on f - iso for non-positive isovalues): the density decays
// nearly exponentially, so ln f is nearly linear in distance and one step lands within a small
// fraction of a voxel of the interpolated isosurface.
#pragma once

#include <cmath>

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/hd.h"

namespace hvc {

struct SeedParams {
  float isovalue = 0.0f;
  bool log_space = true;  // g = ln(f / iso); needs iso > 0
  bool subvoxel = true;   // false: the seed point is the voxel centre (binary-mask EDT)
};

// g > 0 inside (field above the isovalue).
HVC_HD inline float level_value(const float* f, std::size_t idx, const SeedParams& p) {
  const float v = f[idx];
  if (!p.log_space) return v - p.isovalue;
  return std::log(fmaxf(v, 1e-30f)) - std::log(p.isovalue);
}

// Whether a voxel is inside (g > 0), by comparing the field with the isovalue: ln is increasing,
// so no logarithm is taken for the test, which every voxel and its six neighbours make.
HVC_HD inline bool voxel_inside(const float* f, std::size_t idx, const SeedParams& p) {
  const float v = f[idx];
  return p.log_space ? fmaxf(v, 1e-30f) > p.isovalue : v > p.isovalue;
}

// Whether voxel (i, j, k) is a seed: a face neighbour lies on the other side of the isovalue.
// Writes whether the voxel is inside.
// The six neighbours are read at the voxel's index plus or minus a row or a slab, each
// independently of the others (every voxel of the grid makes this test: no index is computed
// again and no read waits on another's answer).
HVC_HD inline bool surface_seed(const float* f, GridDims d, const SeedParams& p, int i, int j,
                                int k, bool& inside) {
  const std::size_t idx = voxel_index(d, i, j, k);
  inside = voxel_inside(f, idx, p);
  const int at[3] = {i, j, k};
  const int size[3] = {d.nx, d.ny, d.nz};
  const std::size_t step[3] = {1, static_cast<std::size_t>(d.nx),
                               static_cast<std::size_t>(d.nx) * static_cast<std::size_t>(d.ny)};
  bool seed = false;
  HVC_UNROLL
  for (int a = 0; a < 3; ++a) {
    const bool above = at[a] + 1 < size[a] && voxel_inside(f, idx + step[a], p) != inside;
    const bool below = at[a] > 0 && voxel_inside(f, idx - step[a], p) != inside;
    seed = seed | above | below;
  }
  return seed;
}

// A seed's estimate of its nearest surface point (world, bohr): one Newton step on the level,
// or the voxel centre for a binary-mask EDT.
HVC_HD inline Vec3f surface_seed_point(const float* f, GridDims d, const GridGeometryT<float>& geom,
                                       const SeedParams& p, int i, int j, int k) {
  const Vec3f x = geom.world_from_index({float(i), float(j), float(k)});
  if (!p.subvoxel) return x;
  // The level's central differences, only at seeds (a thin shell of the grid).
  const std::size_t idx = voxel_index(d, i, j, k);
  const int di[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const float g = level_value(f, idx, p);
  float grad[3];
  for (int a = 0; a < 3; ++a) {
    const int ip = i + di[a][0], jp = j + di[a][1], kp = k + di[a][2];
    const int im = i - di[a][0], jm = j - di[a][1], km = k - di[a][2];
    const bool has_p = voxel_in_bounds(d, ip, jp, kp), has_m = voxel_in_bounds(d, im, jm, km);
    const float gp = has_p ? level_value(f, voxel_index(d, ip, jp, kp), p) : g;
    const float gm = has_m ? level_value(f, voxel_index(d, im, jm, km), p) : g;
    const float span = static_cast<float>((has_p ? 1 : 0) + (has_m ? 1 : 0));
    grad[a] = span > 0.0f ? (gp - gm) / span : 0.0f;
  }
  // World gradient = inverse(axes)^T * index gradient.
  const Mat3<float>& inv = geom.inverse_axes;
  const Vec3f gw{inv.m[0][0] * grad[0] + inv.m[1][0] * grad[1] + inv.m[2][0] * grad[2],
                 inv.m[0][1] * grad[0] + inv.m[1][1] * grad[1] + inv.m[2][1] * grad[2],
                 inv.m[0][2] * grad[0] + inv.m[1][2] * grad[1] + inv.m[2][2] * grad[2]};
  const float gw2 = dot(gw, gw);
  Vec3f s = x;
  if (gw2 > 0.0f) {
    s = x - gw * (g / gw2);
    // A step longer than the voxel diagonal is a bad linearisation (a saddle, a thin feature):
    // keep the voxel centre, the binary-mask answer.
    const Vec3f diag = geom.world_from_index({1.0f, 1.0f, 1.0f}) - geom.origin;
    if (dot(s - x, s - x) > dot(diag, diag)) s = x;
  }
  return s;
}

// Writes d2 = 0 and feature = own index for a seed, d2 = -1 and feature = -1 otherwise, and the
// seed point for seeds. Returns whether the voxel is inside.
HVC_HD inline bool seed_voxel(const float* f, GridDims d, const GridGeometryT<float>& geom,
                              const SeedParams& p, int i, int j, int k, float* d2, int* feature,
                              Vec3f* seed_point) {
  const std::size_t idx = voxel_index(d, i, j, k);
  bool inside = false;
  const bool seed = surface_seed(f, d, p, i, j, k, inside);
  d2[idx] = seed ? 0.0f : -1.0f;
  feature[idx] = seed ? static_cast<int>(idx) : -1;
  if (seed) seed_point[idx] = surface_seed_point(f, d, geom, p, i, j, k);
  return inside;
}

// The nearest seed point among voxel (i, j, k)'s own feature and its neighbours' (the correction
// pass of a feature transform: the seed voxel nearest a voxel's centre need not hold the nearest
// seed point). nb.feature(di, dj, dk) gives a neighbour's feature (-1 outside the grid or for
// none) and nb.seed(di, dj, dk, feature) that feature's seed point: the CPU reads the volumes,
// the GPU a block's tile of both in shared memory. d2 is the squared distance to the chosen seed
// point (3e38 for none).
template <typename Neighbours>
struct NearestFeature {
  const Neighbours& nb;
  Vec3f x;
  int best;
  float d2 = 3.0e38f;
  int tried;  // neighbours mostly share a feature: each run of one is measured once
  HVC_HD NearestFeature(const Neighbours& n, Vec3f at) : nb(n), x(at), best(n.feature(0, 0, 0)) {
    tried = best;
    if (best >= 0) {
      const Vec3f r = x - nb.seed(0, 0, 0, best);
      d2 = dot(r, r);
    }
  }
  HVC_HD void consider(int di, int dj, int dk) {
    const int f = nb.feature(di, dj, dk);
    if (f < 0 || f == best || f == tried) return;
    tried = f;
    const Vec3f r = x - nb.seed(di, dj, dk, f);
    const float r2 = dot(r, r);
    if (r2 < d2) {
      d2 = r2;
      best = f;
    }
  }
};

// Among the 26 neighbours (within the correction band). Writes the squared distance.
template <typename Neighbours>
HVC_HD inline int nearest_feature(const Neighbours& nb, Vec3f x, float& best_d2) {
  NearestFeature<Neighbours> s(nb, x);
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) s.consider(di, dj, dk);
  best_d2 = s.d2;
  return s.best;
}

// Among the 6 face neighbours (beyond the band, where features change slowly from voxel to
// voxel: enough to keep the overestimate, which empty-space skipping must cover, of the 26).
template <typename Neighbours>
HVC_HD inline int nearest_face_feature(const Neighbours& nb, Vec3f x, float& best_d2) {
  NearestFeature<Neighbours> s(nb, x);
  s.consider(-1, 0, 0);
  s.consider(1, 0, 0);
  s.consider(0, -1, 0);
  s.consider(0, 1, 0);
  s.consider(0, 0, -1);
  s.consider(0, 0, 1);
  best_d2 = s.d2;
  return s.best;
}

// The correction passes' band (DistanceTransformSettings::correction_band_voxels): whether a
// voxel whose nearest seed voxel lies `d2` (bohr^2, -1 for none) away takes its 26 neighbours
// (else its 6 face neighbours), for the band's radius squared `band2` (kCorrectEverywhere:
// every voxel does).
constexpr float kCorrectEverywhere = -1.0f;
HVC_HD inline bool within_correction_band(float d2, float band2) {
  return band2 < 0.0f || d2 <= band2;
}

// A correction's choice for a voxel at x: among the 26 neighbours within the band, the 6 beyond.
template <typename Neighbours>
HVC_HD inline int corrected_feature(const Neighbours& nb, bool near, Vec3f x, float& best_d2) {
  return near ? nearest_feature(nb, x, best_d2) : nearest_face_feature(nb, x, best_d2);
}

// Voxel (i, j, k)'s neighbours read from the whole volumes: at the voxel's index plus a
// neighbour's offset, a seed point by the feature already read.
struct VolumeNeighbours {
  const int* features;
  const Vec3f* seed_points;
  GridDims d;
  int i, j, k;
  long long idx;
  HVC_HD VolumeNeighbours(const int* f, const Vec3f* s, GridDims dims, int vi, int vj, int vk)
      : features(f),
        seed_points(s),
        d(dims),
        i(vi),
        j(vj),
        k(vk),
        idx(static_cast<long long>(voxel_index(dims, vi, vj, vk))) {}
  HVC_HD int feature(int di, int dj, int dk) const {
    if (!voxel_in_bounds(d, i + di, j + dj, k + dk)) return -1;
    return features[idx + di +
                    static_cast<long long>(d.nx) * (dj + static_cast<long long>(d.ny) * dk)];
  }
  HVC_HD Vec3f seed(int, int, int, int feature) const { return seed_points[feature]; }
};

// One correction pass at voxel (i, j, k) over the whole volume: writes its nearest feature.
// seed_d2: the separable passes' squared distances (for the band); beyond the band a pass that
// does not correct there (far = false) keeps the voxel's feature.
HVC_HD inline void correct_feature(const int* feature_in, int* feature_out, const Vec3f* seed_point,
                                   const float* seed_d2, float band2, bool far, GridDims d,
                                   const GridGeometryT<float>& geom, int i, int j, int k) {
  const std::size_t idx = voxel_index(d, i, j, k);
  const bool near = within_correction_band(seed_d2[idx], band2);
  if (!near && !far) {
    feature_out[idx] = feature_in[idx];
    return;
  }
  float d2;
  feature_out[idx] = corrected_feature(VolumeNeighbours{feature_in, seed_point, d, i, j, k}, near,
                                       geom.world_from_index({float(i), float(j), float(k)}), d2);
}

// The signed distance of a voxel `d2` (squared) from its seed point, or `empty_distance` where no
// seed exists at all (an isovalue no voxel crosses): + outside everywhere, - inside everywhere.
HVC_HD inline float signed_distance(bool inside, int feature, float d2, float empty_distance) {
  if (feature < 0) return inside ? -empty_distance : empty_distance;
  const float dist = std::sqrt(d2);
  return inside ? -dist : dist;
}

// The last correction pass and the signed distance in one: the distance to the nearest seed
// point among the voxel's own feature and its neighbours'.
template <typename Neighbours>
HVC_HD inline float corrected_signed_distance(const Neighbours& nb, bool near, bool inside, Vec3f x,
                                              float empty_distance) {
  float d2;
  const int best = corrected_feature(nb, near, x, d2);
  return signed_distance(inside, best, d2, empty_distance);
}

// Signed distance of voxel (i, j, k) from its final feature (where no correction pass runs).
HVC_HD inline float signed_distance_from_feature(const int* feature, const Vec3f* seed_point,
                                                 const float* f, const SeedParams& p, GridDims d,
                                                 const GridGeometryT<float>& geom,
                                                 float empty_distance, int i, int j, int k) {
  const std::size_t idx = voxel_index(d, i, j, k);
  const int feat = feature[idx];
  float d2 = 0.0f;
  if (feat >= 0) {
    const Vec3f r = geom.world_from_index({float(i), float(j), float(k)}) - seed_point[feat];
    d2 = dot(r, r);
  }
  return signed_distance(voxel_inside(f, idx, p), feat, d2, empty_distance);
}

}  // namespace hvc
