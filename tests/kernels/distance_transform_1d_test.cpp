// The two forms of one EDT pass agree: the lower-envelope scan (CPU backend, CUDA y and z
// passes) and the direct minimum over a line's seeds (CUDA x pass), on random lines with few
// seeds, many seeds, none, and seeds given in any order.
#include "kernels/sdf/distance_transform_1d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace hvc {
namespace {

struct Line {
  std::vector<float> f;  // squared distances so far, negative = no seed
  std::vector<int> feature;
};

Line random_line(std::mt19937& rng, int n, double seed_share) {
  std::uniform_real_distribution<float> value(0.0f, 4.0f), coin(0.0f, 1.0f);
  Line l{std::vector<float>(n, -1.0f), std::vector<int>(n, -1)};
  for (int q = 0; q < n; ++q) {
    if (coin(rng) < seed_share) {
      l.f[q] = value(rng);
      l.feature[q] = 1000 + q;
    }
  }
  return l;
}

TEST(NearestSeedOnLine, EqualsTheLowerEnvelopeScanForSparseDenseAndEmptyLines) {
  std::mt19937 rng(7);
  int lines = 0;
  for (double share : {0.0, 0.02, 0.1, 0.5, 1.0})
    for (int n : {1, 2, 17, 64, 255}) {
      const float spacing = 0.137f;
      const Line l = random_line(rng, n, share);
      std::vector<float> out(n);
      std::vector<int> feat_out(n), v(n);
      std::vector<float> z(n + 1);
      squared_distance_line(l.f.data(), l.feature.data(), out.data(), feat_out.data(), 1, n,
                            spacing, v.data(), z.data());
      // The seeds, shuffled: the minimum does not depend on their order.
      std::vector<float> f;
      std::vector<int> where;
      for (int q = 0; q < n; ++q)
        if (l.f[q] >= 0.0f) where.push_back(q);
      std::shuffle(where.begin(), where.end(), rng);
      for (int q : where) f.push_back(l.f[q]);
      for (int q = 0; q < n; ++q) {
        float d2;
        const int p = nearest_seed_on_line(f.data(), where.data(), static_cast<int>(where.size()),
                                           q, spacing, d2);
        if (where.empty()) {
          EXPECT_EQ(p, -1);
          EXPECT_EQ(out[q], -1.0f);
          continue;
        }
        EXPECT_NEAR(d2, out[q], 1e-6f * (1.0f + out[q])) << "n " << n << " q " << q;
        // Where the features differ, the two seeds are equally near (a tie within rounding).
        if (1000 + p != feat_out[q]) {
          const float dx = (q - (feat_out[q] - 1000)) * spacing;
          EXPECT_NEAR(l.f[feat_out[q] - 1000] + dx * dx, d2, 1e-6f * (1.0f + d2));
        }
      }
      ++lines;
    }
  EXPECT_EQ(lines, 25);
}

TEST(NearestSeedOnLine, BreaksExactTiesTowardTheLowestSample) {
  // Seeds at 2 and 6 with equal values: sample 4 is equally near both.
  const std::vector<float> f = {0.5f, 0.5f};
  const std::vector<int> where = {6, 2};
  float d2;
  EXPECT_EQ(nearest_seed_on_line(f.data(), where.data(), 2, 4, 1.0f, d2), 2);
  EXPECT_FLOAT_EQ(d2, 4.5f);
}

}  // namespace
}  // namespace hvc
