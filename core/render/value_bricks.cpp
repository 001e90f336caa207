#include "core/render/value_bricks.h"

#include <algorithm>
#include <cmath>

namespace hvc {
namespace {

// Bricks along an axis of n points: n - 1 cells in bricks of `size`; a one-point axis has one.
int brick_count(int n, int size) { return n > 1 ? (n - 2) / size + 1 : 1; }

// The corner voxels of brick b along an axis of n points: [first, last].
int first_voxel(int b, int size) { return b * size; }
int last_voxel(int b, int size, int n) { return std::min(b * size + size, n - 1); }

// The value range of each x column over some rows: NaN is flagged apart, as the comparisons
// skip it.
struct ColumnRanges {
  std::vector<float> lo, hi;
  std::vector<unsigned char> nan;
  explicit ColumnRanges(std::size_t n) : lo(n), hi(n), nan(n) {}
  void reset() {
    std::fill(lo.begin(), lo.end(), INFINITY);
    std::fill(hi.begin(), hi.end(), -INFINITY);
    std::fill(nan.begin(), nan.end(), 0);
  }
};

// Folds one row of the volume into the column ranges. Compiled for x86-64-v3 too (picked at load
// time), as the renderer's pixel loop is: the summary of a new 256^3 volume is paid at every time
// step there.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void fold_row(const float* row, ColumnRanges& c) {
  float* lo = c.lo.data();
  float* hi = c.hi.data();
  unsigned char* nan = c.nan.data();
  const std::size_t n = c.lo.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float x = row[i];
    lo[i] = x < lo[i] ? x : lo[i];
    hi[i] = x > hi[i] ? x : hi[i];
    nan[i] |= static_cast<unsigned char>(x != x);
  }
}

}  // namespace

BrickRanges summarise_bricks(const NodeVolume& volume, int size) {
  const GridDims d = volume.layout.dims;
  if (size <= 0) {
    size = 4;
    auto count = [&](int s) {
      return GridDims{brick_count(d.nx, s), brick_count(d.ny, s), brick_count(d.nz, s)}.count();
    };
    while (count(size) > kMaxBricksPerQuery) size *= 2;
  }
  BrickRanges r;
  r.dims = d;
  r.size = size;
  r.bricks = {brick_count(d.nx, size), brick_count(d.ny, size), brick_count(d.nz, size)};
  r.min.assign(r.bricks.count(), INFINITY);
  r.max.assign(r.bricks.count(), -INFINITY);
  // Per row of bricks (bj, bk): the range of every x column over the bricks' rows first
  // (whole rows, element by element, which vectorises), then of each brick's columns.
  ColumnRanges columns(static_cast<std::size_t>(d.nx));
  for (int bk = 0; bk < r.bricks.nz; ++bk)
    for (int bj = 0; bj < r.bricks.ny; ++bj) {
      columns.reset();
      for (int k = first_voxel(bk, size); k <= last_voxel(bk, size, d.nz); ++k)
        for (int j = first_voxel(bj, size); j <= last_voxel(bj, size, d.ny); ++j)
          fold_row(volume.values().data() + voxel_index(d, 0, j, k), columns);
      for (int bi = 0; bi < r.bricks.nx; ++bi) {
        float lo = INFINITY, hi = -INFINITY;
        bool nan = false;
        for (int i = first_voxel(bi, size); i <= last_voxel(bi, size, d.nx); ++i) {
          lo = columns.lo[i] < lo ? columns.lo[i] : lo;
          hi = columns.hi[i] > hi ? columns.hi[i] : hi;
          nan |= columns.nan[i] != 0;
        }
        const std::size_t b = voxel_index(r.bricks, bi, bj, bk);
        r.min[b] = nan ? -INFINITY : lo;
        r.max[b] = nan ? INFINITY : hi;
      }
    }
  return r;
}

IndexBox index_box_where(const BrickRanges& r, float lo, float hi) {
  int first[3] = {r.bricks.nx, r.bricks.ny, r.bricks.nz}, last[3] = {-1, -1, -1};
  for (int bk = 0; bk < r.bricks.nz; ++bk)
    for (int bj = 0; bj < r.bricks.ny; ++bj)
      for (int bi = 0; bi < r.bricks.nx; ++bi) {
        const std::size_t b = voxel_index(r.bricks, bi, bj, bk);
        if (r.max[b] < lo || r.min[b] > hi) continue;
        const int at[3] = {bi, bj, bk};
        for (int a = 0; a < 3; ++a) {
          first[a] = std::min(first[a], at[a]);
          last[a] = std::max(last[a], at[a]);
        }
      }
  IndexBox box;  // unbounded, narrowed below
  if (last[0] < 0) {
    box.lo = {1.0f, 1.0f, 1.0f};
    box.hi = {0.0f, 0.0f, 0.0f};
    return box;
  }
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = static_cast<float>(first_voxel(first[a], r.size));
    box.hi[a] = static_cast<float>(last_voxel(last[a], r.size, r.dims[a]));
  }
  return box;
}

}  // namespace hvc
