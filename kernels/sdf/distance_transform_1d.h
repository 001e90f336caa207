// One pass of the separable exact Euclidean distance transform (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): the lower envelope of parabolas along one
// line, carrying the feature (the seed each distance is measured to). Three passes, one per
// axis, give the exact squared distance from every voxel centre to the nearest seed voxel
// centre on an orthogonal grid with any spacing. Written once for host and device: the CPU
// backend runs it per line on threads, the CUDA backend a thread per part of a line (below) for
// the y and z passes.
#pragma once

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"

namespace hvc {

// One entry of a line's lower envelope: a parabola's sample, its value there and its feature,
// and where along the line it starts to be the lowest. 16 bytes, so that a GPU thread stores or
// loads an entry in one access.
struct alignas(16) EnvelopeEntry {
  int sample;
  float value;
  int feature;
  float start;
};

// One line's lower envelope, n entries, entry e at entries[e * stride]. The CUDA backend
// interleaves the scratch of neighbouring lines (stride = line count) so that a warp's threads,
// one line each, touch neighbouring entries instead of one sector each.
struct EnvelopeScratch {
  EnvelopeEntry* entries = nullptr;
  long long stride = 1;
};

// A line's parts: the scan is sequential along a line, so a line may be cut into parts whose
// envelopes are made at once (a GPU thread each, where a thread per line would leave most of
// the device idle), and each sample then takes the lowest of the parts' lowest parabolas: the
// lower envelope of a union is the pointwise minimum of the parts' envelopes, so the distances
// are those of the whole line's scan (a tie within rounding may pick another, equally near
// seed). The CUDA backend cuts its lines into 4 (BackendOptions::cuda_edt_line_parts), the CPU
// backend, one thread per line anyway, not at all.
constexpr int kEnvelopeMaxLineParts = 4;

// Samples [first, first + count) of part `part` of `parts` of a line of n samples. Part p's
// entries start at entry `first` of the line's scratch (a part's envelope has at most as many
// entries as samples).
struct LinePart {
  int first = 0, count = 0;
};
HVC_HD inline LinePart line_part(int n, int part, int parts) {
  const int first = static_cast<int>(static_cast<long long>(n) * part / parts);
  const int end = static_cast<int>(static_cast<long long>(n) * (part + 1) / parts);
  return {first, end - first};
}

constexpr float kEnvelopeNone = -3.0e38f, kEnvelopeEnd = 3.0e38f;

// The lower envelope of the parabolas of samples [first, first + count) of a line of samples at
// in[q * stride] (squared distances, negative = no seed yet) with features feat_in[q * stride]:
// its entries at scratch entry 0, 1, ... in order along the line; returns how many (0 where no
// seed reaches the part). spacing: sample distance (bohr).
// The envelope's top parabola is kept in registers and each entry carries its value and feature,
// so the scan reads the line only in order, several samples ahead, and never waits on a load of
// a sample it read before: on a GPU, a thread per line, those waits were the pass's time.
HVC_HD inline int line_envelope(const float* in, const int* feat_in, long long stride, int first,
                                int count, float spacing, const EnvelopeScratch& scratch) {
  using Parabola = EnvelopeEntry;
  auto store = [&](int e, const Parabola& p) { scratch.entries[e * scratch.stride] = p; };
  auto load = [&](int e) { return scratch.entries[e * scratch.stride]; };
  // Entries 0..k - 2 in the scratch, entry k - 1 in `below` (k >= 1) and entry k in `top`: a pop
  // takes `below` at once and loads the entry under it for the next pop, so the scan does not
  // wait on a load at every pop (on a GPU, a thread per line, those waits were the z pass's time).
  int k = -1;
  Parabola top{}, below{};
  // The line is read kAhead samples ahead of the scan (in registers on a GPU), so a load's
  // latency passes under the scan of the samples before it.
  constexpr int kAhead = 8;
  const int end = first + count;
  float f_ahead[kAhead];
  int feat_ahead[kAhead];
  HVC_UNROLL
  for (int c = 0; c < kAhead; ++c) {
    f_ahead[c] = first + c < end ? in[(first + c) * stride] : -1.0f;
    feat_ahead[c] = first + c < end ? feat_in[(first + c) * stride] : -1;
  }
  for (int q0 = first; q0 < end; q0 += kAhead) {
    HVC_UNROLL
    for (int c = 0; c < kAhead; ++c) {
      const int q = q0 + c;
      const float fq = f_ahead[c];
      const int feat_q = feat_ahead[c];
      if (q + kAhead < end) {
        f_ahead[c] = in[(q + kAhead) * stride];
        feat_ahead[c] = feat_in[(q + kAhead) * stride];
      }
      if (q >= end || fq < 0.0f) continue;  // past the end, or no seed reaches this sample
      const float xq = static_cast<float>(q) * spacing;
      for (;;) {
        if (k < 0) {
          k = 0;
          top = Parabola{q, fq, feat_q, kEnvelopeNone};
          break;
        }
        // Where the new parabola meets the top one, s = rise / run, with run > 0 (q is past the
        // top's sample): compared as rise <= start * run, so that only a push divides (a pop
        // would wait on a division at every parabola it removes).
        const float xp = static_cast<float>(top.sample) * spacing;
        const float rise = (fq + xq * xq) - (top.value + xp * xp);
        const float run = 2.0f * (xq - xp);
        if (rise <= top.start * run) {
          if (--k >= 0) {
            top = below;
            if (k >= 1) below = load(k - 1);
          }
          continue;
        }
        if (k >= 1) store(k - 1, below);
        below = top;
        ++k;
        top = Parabola{q, fq, feat_q, rise / run};
        break;
      }
    }
  }
  if (k < 0) return 0;
  if (k >= 1) store(k - 1, below);
  store(k, top);
  return k + 1;
}

// The envelope of part `part` of a line (line_part), written at the part's place in the line's
// scratch; returns its entry count.
HVC_HD inline int line_part_envelope(const float* in, const int* feat_in, long long stride, int n,
                                     int part, int parts, float spacing,
                                     const EnvelopeScratch& line_scratch) {
  const LinePart lp = line_part(n, part, parts);
  return line_envelope(
      in, feat_in, stride, lp.first, lp.count, spacing,
      {line_scratch.entries + lp.first * line_scratch.stride, line_scratch.stride});
}

// Walks one part's envelope along the line: the parabola lowest at the sample last asked, the
// two after it loaded before they are needed.
struct EnvelopeCursor {
  EnvelopeScratch scratch;
  int size = 0, j = 0;
  EnvelopeEntry here{}, next{}, after{};

  HVC_HD EnvelopeEntry entry(int e) const {
    return e < size ? scratch.entries[e * scratch.stride]
                    : EnvelopeEntry{0, 0.0f, -1, kEnvelopeEnd};
  }
  // Placed at x: the last entry that starts before x (the first starts at kEnvelopeNone), found
  // by bisection, as the scan of the whole line would hold at x.
  HVC_HD void start_at(float x) {
    int lo = 0, hi = size - 1;  // entry lo starts before x; entries past hi do not
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (scratch.entries[mid * scratch.stride].start < x) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    j = lo;
    here = entry(j);
    next = entry(j + 1);
    after = entry(j + 2);
  }
  HVC_HD void advance_to(float x) {
    while (next.start < x) {
      here = next;
      next = after;
      ++j;
      after = entry(j + 2);
    }
  }
};

// Samples of part `part` of a line of n from the envelopes of all its parts (their entry counts
// in `sizes`): at each sample the lowest of the parts' lowest parabolas, a tie going to the
// earlier part (the lower samples, as the scan of the whole line chooses); -1 where no part has
// a seed.
template <int kParts>
HVC_HD inline void fill_line_part(float* out, int* feat_out, long long stride, int n, int part,
                                  float spacing, const EnvelopeScratch& line_scratch,
                                  const int* sizes) {
  const LinePart mine = line_part(n, part, kParts);
  if (mine.count == 0) return;
  EnvelopeCursor cursors[kParts];
  const float x0 = static_cast<float>(mine.first) * spacing;
  HVC_UNROLL
  for (int p = 0; p < kParts; ++p) {
    const LinePart lp = line_part(n, p, kParts);
    cursors[p].scratch = {line_scratch.entries + lp.first * line_scratch.stride,
                          line_scratch.stride};
    cursors[p].size = sizes[p];
    if (sizes[p] > 0) cursors[p].start_at(x0);
  }
  for (int q = mine.first; q < mine.first + mine.count; ++q) {
    const float xq = static_cast<float>(q) * spacing;
    float best = -1.0f;
    int feature = -1;
    HVC_UNROLL
    for (int p = 0; p < kParts; ++p) {
      if (cursors[p].size == 0) continue;
      cursors[p].advance_to(xq);
      const float dx = xq - static_cast<float>(cursors[p].here.sample) * spacing;
      const float e = cursors[p].here.value + dx * dx;
      if (feature < 0 || e < best) {
        best = e;
        feature = cursors[p].here.feature;
      }
    }
    out[q * stride] = best;
    feat_out[q * stride] = feature;
  }
}

// One line of n samples at in[q * stride] (squared distances, negative = no seed yet) with
// features feat_in[q * stride]: writes out/feat_out at the same offsets, cut into kParts parts
// made one after another, as the CUDA backend makes them at once. The scratch holds n entries.
template <int kParts>
HVC_HD inline void squared_distance_line_in_parts(const float* in, const int* feat_in, float* out,
                                                  int* feat_out, long long stride, int n,
                                                  float spacing, const EnvelopeScratch& scratch) {
  int sizes[kParts];
  for (int p = 0; p < kParts; ++p)
    sizes[p] = line_part_envelope(in, feat_in, stride, n, p, kParts, spacing, scratch);
  for (int p = 0; p < kParts; ++p)
    fill_line_part<kParts>(out, feat_out, stride, n, p, spacing, scratch, sizes);
}
// The same for `parts` parts, 1 to kEnvelopeMaxLineParts (clamped).
HVC_HD inline void squared_distance_line(const float* in, const int* feat_in, float* out,
                                         int* feat_out, long long stride, int n, float spacing,
                                         const EnvelopeScratch& scratch, int parts = 1) {
  switch (parts <= 1 ? 1 : (parts >= kEnvelopeMaxLineParts ? kEnvelopeMaxLineParts : parts)) {
    case 1:
      return squared_distance_line_in_parts<1>(in, feat_in, out, feat_out, stride, n, spacing,
                                               scratch);
    case 2:
      return squared_distance_line_in_parts<2>(in, feat_in, out, feat_out, stride, n, spacing,
                                               scratch);
    case 3:
      return squared_distance_line_in_parts<3>(in, feat_in, out, feat_out, stride, n, spacing,
                                               scratch);
    default:
      return squared_distance_line_in_parts<4>(in, feat_in, out, feat_out, stride, n, spacing,
                                               scratch);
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
