// One pass of the separable exact Euclidean distance transform (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): the lower envelope of parabolas along one
// line, carrying the feature (the seed each distance is measured to). Three passes, one per
// axis, give the exact squared distance from every voxel centre to the nearest seed voxel
// centre on an orthogonal grid with any spacing. Written once for host and device: the CPU
// backend runs it per line on threads, the CUDA backend a thread per line for the y and z passes.
#pragma once

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"

namespace hvc {

// One line's lower envelope, n entries, entry e at [e * stride] of each array: a parabola's
// sample, its value there and its feature, and where along the line it starts to be the lowest.
// The CUDA backend interleaves the scratch of neighbouring lines (stride = line count) so that a
// warp's threads, one line each, touch neighbouring words instead of one sector each.
struct EnvelopeScratch {
  int* sample = nullptr;
  float* value = nullptr;
  int* feature = nullptr;
  float* start = nullptr;
  long long stride = 1;
};

// Line of n samples at in[q * stride] (squared distances, negative = no seed yet) with features
// feat_in[q * stride]; writes out/feat_out at the same offsets. spacing: sample distance (bohr).
// The envelope's top parabola is kept in registers and each entry carries its value and feature,
// so the scan reads the line only in order, several samples ahead, and never waits on a load of
// a sample it read before: on a GPU, a thread per line, those waits were the pass's time.
HVC_HD inline void squared_distance_line(const float* in, const int* feat_in, float* out,
                                         int* feat_out, long long stride, int n, float spacing,
                                         const EnvelopeScratch& scratch) {
  struct Parabola {
    int sample;
    float value;
    int feature;
    float start;
  };
  auto store = [&](int e, const Parabola& p) {
    const long long at = e * scratch.stride;
    scratch.sample[at] = p.sample;
    scratch.value[at] = p.value;
    scratch.feature[at] = p.feature;
    scratch.start[at] = p.start;
  };
  auto load = [&](int e) {
    const long long at = e * scratch.stride;
    return Parabola{scratch.sample[at], scratch.value[at], scratch.feature[at], scratch.start[at]};
  };
  constexpr float kNone = -3.0e38f, kEnd = 3.0e38f;
  // Entries 0..k - 2 in the scratch, entry k - 1 in `below` (k >= 1) and entry k in `top`: a pop
  // takes `below` at once and loads the entry under it for the next pop, so the scan does not
  // wait on a load at every pop (on a GPU, a thread per line, those waits were the z pass's time).
  int k = -1;
  Parabola top{}, below{};
  // The line is read kAhead samples ahead of the scan (in registers on a GPU), so a load's
  // latency passes under the scan of the samples before it.
  constexpr int kAhead = 8;
  float f_ahead[kAhead];
  int feat_ahead[kAhead];
  HVC_UNROLL
  for (int c = 0; c < kAhead; ++c) {
    f_ahead[c] = c < n ? in[c * stride] : -1.0f;
    feat_ahead[c] = c < n ? feat_in[c * stride] : -1;
  }
  for (int q0 = 0; q0 < n; q0 += kAhead) {
    HVC_UNROLL
    for (int c = 0; c < kAhead; ++c) {
      const int q = q0 + c;
      const float fq = f_ahead[c];
      const int feat_q = feat_ahead[c];
      if (q + kAhead < n) {
        f_ahead[c] = in[(q + kAhead) * stride];
        feat_ahead[c] = feat_in[(q + kAhead) * stride];
      }
      if (q >= n || fq < 0.0f) continue;  // past the end, or no seed reaches this sample
      const float xq = static_cast<float>(q) * spacing;
      for (;;) {
        if (k < 0) {
          k = 0;
          top = Parabola{q, fq, feat_q, kNone};
          break;
        }
        const float xp = static_cast<float>(top.sample) * spacing;
        const float s = ((fq + xq * xq) - (top.value + xp * xp)) / (2.0f * (xq - xp));
        if (s <= top.start) {
          if (--k >= 0) {
            top = below;
            if (k >= 1) below = load(k - 1);
          }
          continue;
        }
        if (k >= 1) store(k - 1, below);
        below = top;
        ++k;
        top = Parabola{q, fq, feat_q, s};
        break;
      }
    }
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      out[q * stride] = -1.0f;
      feat_out[q * stride] = -1;
    }
    return;
  }
  if (k >= 1) store(k - 1, below);
  store(k, top);
  // The parabola lowest at each sample; the two after it are loaded before they are needed.
  const Parabola end{0, 0.0f, -1, kEnd};
  int j = 0;
  Parabola here = load(0);
  Parabola next = k >= 1 ? load(1) : end;
  Parabola after = k >= 2 ? load(2) : end;
  for (int q = 0; q < n; ++q) {
    const float xq = static_cast<float>(q) * spacing;
    while (next.start < xq) {
      here = next;
      next = after;
      ++j;
      after = j + 2 <= k ? load(j + 2) : end;
    }
    const float dx = xq - static_cast<float>(here.sample) * spacing;
    out[q * stride] = here.value + dx * dx;
    feat_out[q * stride] = here.feature;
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
