// One pass of the separable exact Euclidean distance transform (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): the lower envelope of parabolas along one
// line, carrying the feature (the seed each distance is measured to). Three passes, one per
// axis, give the exact squared distance from every voxel centre to the nearest seed voxel
// centre on an orthogonal grid with any spacing. Written once for host and device: the CPU
// backend runs it per line on threads, the CUDA backend a thread per line.
#pragma once

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"

namespace hvc {

// Line of n samples at in[q * stride] (squared distances, negative = no seed yet) with features
// feat_in[q * stride]; writes out/feat_out at the same offsets. spacing: sample distance (bohr).
// Scratch: v (n ints), z (n + 1 floats), element q at [q * scratch_stride]: the CUDA backend
// interleaves the scratch of neighbouring lines (stride = line count) so that a warp's threads,
// one line each, touch neighbouring words instead of one sector each.
HVC_HD inline void squared_distance_line(const float* in, const int* feat_in, float* out,
                                         int* feat_out, long long stride, int n, float spacing,
                                         int* v_scratch, float* z_scratch,
                                         long long scratch_stride = 1) {
  auto v = [&](int q) -> int& { return v_scratch[q * scratch_stride]; };
  auto z = [&](int q) -> float& { return z_scratch[q * scratch_stride]; };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = in[q * stride];
    if (fq < 0.0f) continue;  // no seed reaches this sample along the earlier axes
    const float xq = static_cast<float>(q) * spacing;
    for (;;) {
      if (k < 0) {
        k = 0;
        v(0) = q;
        z(0) = -3.0e38f;
        z(1) = 3.0e38f;
        break;
      }
      const int p = v(k);
      const float xp = static_cast<float>(p) * spacing;
      const float s = ((fq + xq * xq) - (in[p * stride] + xp * xp)) / (2.0f * (xq - xp));
      if (s <= z(k)) {
        --k;
        continue;
      }
      ++k;
      v(k) = q;
      z(k) = s;
      z(k + 1) = 3.0e38f;
      break;
    }
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      out[q * stride] = -1.0f;
      feat_out[q * stride] = -1;
    }
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    const float xq = static_cast<float>(q) * spacing;
    while (z(j + 1) < xq) ++j;
    const int p = v(j);
    const float dx = xq - static_cast<float>(p) * spacing;
    out[q * stride] = in[p * stride] + dx * dx;
    feat_out[q * stride] = feat_in[p * stride];
  }
}

// The same lower envelope at one sample q by a direct minimum over the line's m seeds (value
// f[i] at sample where[i], in any order): equal to the scan's output there, ties going to the
// lowest sample as in the scan. Independent per sample, so a CUDA block can fill a line with
// one thread per sample, reading and writing it coalesced; the cost is m per sample, and a line
// crossing a surface holds a few seeds. Returns the sample chosen, or -1 where m = 0.
HVC_HD inline int nearest_seed_on_line(const float* f, const int* where, int m, int q,
                                       float spacing, float& d2) {
  int best = -1;
  d2 = -1.0f;
  const float xq = static_cast<float>(q) * spacing;
  for (int i = 0; i < m; ++i) {
    const int p = where[i];
    const float dx = xq - static_cast<float>(p) * spacing;
    const float e = f[i] + dx * dx;
    if (best < 0 || e < d2 || (e == d2 && p < best)) {
      best = p;
      d2 = e;
    }
  }
  return best;
}

}  // namespace hvc

namespace hvc {

// The lines of pass `axis`: line number -> first voxel, stride and length. There are
// dims.count() / dims[axis] lines.
struct EdtLine {
  long long start = 0, stride = 1;
  int n = 0;
};

HVC_HD inline EdtLine edt_line(int axis, GridDims d, long long line) {
  EdtLine l;
  const long long nx = d.nx, ny = d.ny;
  if (axis == 0) {
    l.start = line * nx;  // (0, j, k) with line = j + ny * k
    l.stride = 1;
    l.n = d.nx;
  } else if (axis == 1) {
    const long long i = line % nx, k = line / nx;
    l.start = i + nx * ny * k;
    l.stride = nx;
    l.n = d.ny;
  } else {
    l.start = line;  // (i, j, 0) with line = i + nx * j
    l.stride = nx * ny;
    l.n = d.nz;
  }
  return l;
}

HVC_HD inline long long edt_line_count(int axis, GridDims d) {
  return static_cast<long long>(d.count()) / d[axis];
}

}  // namespace hvc
