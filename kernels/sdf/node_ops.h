// Per-voxel work of the scene tree's geometric nodes, written once for the CPU and CUDA
// backends: voxelising the balls-and-sticks primitives, combining two SDF volumes, and the
// transfer function's extinction resampled onto the lighting volume's grid. Each node's body
// (the *Voxel structs at the end) gives voxel (i, j, k)'s value on the host or the device; a
// backend runs it over the grid with its for_each_voxel (the CPU's thread pool, one CUDA thread
// per voxel: kernels/cuda/voxel_thread.cuh), so a new voxel-wise node is a body here and one
// call in each backend.
#pragma once

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"
#include "kernels/optics/transfer_function.h"
#include "kernels/sdf/sdf_ops.h"
#include "kernels/sdf/sdf_primitives.h"

namespace hvc {

// A capsule around segment ab (a == b: a sphere), bohr.
struct SdfPrimitive {
  Vec3f a, b;
  float radius = 0.0f;
};

// Distance at voxel (i, j, k) to the union of `count` primitives; `empty` where there are none.
HVC_HD inline float primitives_voxel(const GridGeometryT<float>& g, const SdfPrimitive* prims,
                                     int count, float empty, int i, int j, int k) {
  const Vec3f p = g.world_from_index(Vec3f{float(i), float(j), float(k)});
  float d = empty;
  for (int n = 0; n < count; ++n)
    d = sdf_union(d, sdf_capsule(p, prims[n].a, prims[n].b, prims[n].radius));
  return d;
}

enum class SdfCombine : int { kUnion, kIntersection, kDifference, kSmoothUnion };

// smoothness: the smooth union's blend width (bohr, > 0); unused by the others.
HVC_HD inline float combine_sdf(SdfCombine op, float a, float b, float smoothness) {
  switch (op) {
    case SdfCombine::kUnion:
      return sdf_union(a, b);
    case SdfCombine::kIntersection:
      return sdf_intersection(a, b);
    case SdfCombine::kDifference:
      return sdf_difference(a, b);
    case SdfCombine::kSmoothUnion:
      break;
  }
  return sdf_smooth_union(a, b, smoothness);
}

// Extinction at voxel (i, j, k) of a lighting grid whose index steps are `ratio` steps of the
// shape's grid (same origin): the shape SDF sampled there, through the transfer function, with
// the highlight's bands where the transfer function has any (the caller sets band_count to 0
// where the view does not draw them). The terms and the highlight's shape are made once per
// volume, not per voxel.
HVC_HD inline float extinction_voxel(const float* shape, GridDims shape_dims, Vec3f ratio,
                                     const TransferFunctionTerms& tf,
                                     const HighlightShape& highlight, int i, int j, int k) {
  const float d = sample_trilinear(shape, shape_dims, Vec3f{i * ratio.x, j * ratio.y, k * ratio.z});
  const float sigma = tf_extinction(tf, d);
  if (highlight.band_count <= 0.0f) return sigma;
  return highlighted_extinction(tf, sigma, d, highlight_coefficient(highlight, d));
}

// The bodies, holding what they read (host or device pointers, as the backend has them).
struct PrimitivesVoxel {
  GridGeometryT<float> geometry;
  const SdfPrimitive* primitives;
  int count;
  float empty;
  HVC_HD float operator()(int i, int j, int k) const {
    return primitives_voxel(geometry, primitives, count, empty, i, j, k);
  }
};

struct CombineVoxel {
  SdfCombine op;
  float smoothness;
  const float* a;
  const float* b;
  GridDims dims;  // both volumes'
  HVC_HD float operator()(int i, int j, int k) const {
    const std::size_t n = voxel_index(dims, i, j, k);
    return combine_sdf(op, a[n], b[n], smoothness);
  }
};

struct ExtinctionVoxel {
  const float* shape;
  GridDims shape_dims;
  Vec3f ratio;
  TransferFunctionTerms terms;
  HighlightShape highlight;
  ExtinctionVoxel(const float* s, GridDims dims, Vec3f r, const TransferFunctionParams& tf)
      : shape(s), shape_dims(dims), ratio(r), terms(tf), highlight(highlight_shape(tf)) {}
  HVC_HD float operator()(int i, int j, int k) const {
    return extinction_voxel(shape, shape_dims, ratio, terms, highlight, i, j, k);
  }
};

}  // namespace hvc
