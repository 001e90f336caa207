// The two forms of one EDT pass agree: the lower-envelope scan (CPU backend, CUDA y and z
// passes) and the direct minimum over a line's seeds (CUDA x pass), on random lines with few
// seeds, many seeds, none, and seeds given in any order.
#include "kernels/sdf/distance_transform_1d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
      std::vector<int> feat_out(n);
      std::vector<EnvelopeEntry> entries(n);
      squared_distance_line(l.f.data(), l.feature.data(), out.data(), feat_out.data(), 1, n,
                            spacing, {entries.data()});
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

// As the CUDA backend runs it: lines interleaved in memory and their scratch interleaved too
// (stride = the line count), with long runs of samples where one parabola stays lowest and
// stretches where each new sample pops the ones before it.
TEST(LowerEnvelopeScan, GivesEachSamplesNearestSeedOnInterleavedLinesAndScratch) {
  std::mt19937 rng(11);
  constexpr int kLines = 3, kN = 97;
  const float spacing = 0.21f;
  std::vector<float> in(kLines * kN), out(kLines * kN);
  std::vector<int> feat_in(kLines * kN), feat_out(kLines * kN);
  std::vector<EnvelopeEntry> entries(kLines * kN);
  for (int line = 0; line < kLines; ++line) {
    Line l = random_line(rng, kN, line == 0 ? 0.05 : 0.6);
    l.f[40] = 1.5f;  // at least one seed on every line
    l.feature[40] = 1040;
    for (int q = 0; q < kN; ++q) {
      // Line 2 falls steeply: every new seed sits below the envelope's last parabolas.
      in[line + q * kLines] = line == 2 && l.f[q] >= 0.0f ? float(kN - q) : l.f[q];
      feat_in[line + q * kLines] = l.feature[q];
    }
  }
  for (int parts = 1; parts <= kEnvelopeMaxLineParts; ++parts) {
    for (int line = 0; line < kLines; ++line) {
      squared_distance_line(in.data() + line, feat_in.data() + line, out.data() + line,
                            feat_out.data() + line, kLines, kN, spacing,
                            {entries.data() + line, kLines}, parts);
    }
    for (int line = 0; line < kLines; ++line)
      for (int q = 0; q < kN; ++q) {
        float best = -1.0f;
        for (int p = 0; p < kN; ++p) {
          const float fp = in[line + p * kLines];
          if (fp < 0.0f) continue;
          const float dx = float(q - p) * spacing;
          if (best < 0.0f || fp + dx * dx < best) best = fp + dx * dx;
        }
        const float got = out[line + q * kLines];
        ASSERT_NEAR(got, best, 1e-5f * (1.0f + best))
            << "line " << line << " sample " << q << " parts " << parts;
        // The feature is that of a seed at this distance.
        const int p = feat_out[line + q * kLines] - 1000;
        ASSERT_GE(p, 0);
        const float dx = float(q - p) * spacing;
        EXPECT_NEAR(in[line + p * kLines] + dx * dx, got, 1e-5f * (1.0f + got));
      }
  }
}

// A line cut into parts gives what the whole line's scan gives: each part's envelope, then each
// sample the lowest of the parts' parabolas (a seedless part, a part whose own samples are all
// nearer a seed in the other, parts of one sample).
TEST(LowerEnvelopeScan, InPartsGivesWhatTheWholeLineGives) {
  std::mt19937 rng(23);
  const float spacing = 0.173f;
  int lines = 0;
  for (double share : {0.0, 0.03, 0.3, 1.0})
    for (int n : {1, 2, 3, 16, 61, 256}) {
      Line l = random_line(rng, n, share);
      if (share == 0.03 && n > 2) {  // seeds in the first part only
        for (int q = n / 2; q < n; ++q) l.f[q] = -1.0f;
        l.f[0] = 0.0f;
        l.feature[0] = 1000;
      }
      std::vector<float> whole(n), cut(n);
      std::vector<int> whole_feat(n), cut_feat(n);
      std::vector<EnvelopeEntry> entries(n);
      squared_distance_line(l.f.data(), l.feature.data(), whole.data(), whole_feat.data(), 1, n,
                            spacing, {entries.data()}, 1);
      for (int parts = 2; parts <= kEnvelopeMaxLineParts; ++parts) {
        squared_distance_line(l.f.data(), l.feature.data(), cut.data(), cut_feat.data(), 1, n,
                              spacing, {entries.data()}, parts);
        for (int q = 0; q < n; ++q) {
          ASSERT_NEAR(cut[q], whole[q], 1e-6f * (1.0f + whole[q]))
              << "n " << n << " q " << q << " parts " << parts;
          if (whole[q] < 0.0f) {
            EXPECT_EQ(cut_feat[q], -1);
          } else if (cut_feat[q] != whole_feat[q]) {  // a tie within rounding
            const float dx = (q - (cut_feat[q] - 1000)) * spacing;
            EXPECT_NEAR(l.f[cut_feat[q] - 1000] + dx * dx, whole[q], 1e-6f * (1.0f + whole[q]));
          }
        }
      }
      ++lines;
    }
  EXPECT_EQ(lines, 24);
}

}  // namespace
}  // namespace hvc
