// The hard-case catalogue (issue: "hard cases that stay numerically stable"). Each test names the
// numerical trap it guards against and asserts finite, bounded, sensible output on every backend
// this machine runs (CUDA on the GPU machine); each render also matches an independent reference
// (tests/core/render/reference_integrator.h: double precision, a fine step, no skipping) within
// a stated tolerance. Cases that live next to their subject are listed
// in docs/accuracy.md with their test names: ray/box (tests/kernels/ray_box_test.cpp), opacity
// and compositing (compositing_test.cpp), sphere tracing (sphere_trace_test.cpp), renderer
// cameras and steps (core/render/hard_cases_test.cpp), the string (plucked_string_test.cpp,
// core/audio/string_voice_test.cpp) and the SDF (core/backend/distance_transform_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/backend/backends.h"
#include "core/field/volume_layout.h"
#include "core/render/hand_made_frames.h"
#include "core/render/reference_integrator.h"
#include "core/render/render_support.h"
#include "kernels/field/trilinear.h"
#include "kernels/optics/compositing.h"

namespace hvc {
namespace {

using testing::builtin_scene;
using testing::expect_near_reference;
using testing::frame_of;
using testing::volume;

// Not NaN and not infinite, tested on the bits so that no compiler flag can fold it away.
bool finite_bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return (b & 0x7f800000u) != 0x7f800000u;
}

void expect_sane(Backend& b, const RenderFrame& f, const std::string& what) {
  RenderOutput out;
  const Status s = b.render(f, {.rgb8 = true, .rgb_float = true}, out);
  ASSERT_TRUE(s.ok()) << what << ": " << s.to_string();
  for (float v : out.rgb) {
    ASSERT_TRUE(finite_bits(v)) << what << " on " << b.describe();
    ASSERT_GE(v, 0.0f) << what;
    ASSERT_LE(v, 1.5f) << what;
  }
}

class HardCasesOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(HardCasesOnEachBackend);

TEST_P(HardCasesOnEachBackend, ConstantFieldsWithZeroGradientShadeWithoutNan) {
  Backend* b = &backend();
  // Guards: normalising a zero gradient (0/0) in shading; a constant SDF inside the shell.
  auto sdf = volume(17, 0.25f, [](Vec3f) { return -0.3f; });  // every voxel in the shell
  auto esp = volume(17, 0.25f, [](Vec3f) { return 0.0f; });
  expect_sane(*b, frame_of(sdf, esp), "constant SDF");
  expect_near_reference(*b, frame_of(sdf, esp), "constant SDF");
}

TEST_P(HardCasesOnEachBackend, StepDiscontinuityAndOneVoxelFeatureStayBounded) {
  Backend* b = &backend();
  // Guards: gradients of a jump (huge central differences), features thinner than the step.
  auto step = volume(25, 0.25f, [](Vec3f p) { return p.x < 0.1f ? -0.5f : 2.0f; });
  auto thin = volume(25, 0.25f, [](Vec3f p) { return std::fabs(p.y) < 0.13f ? -0.2f : 1.0f; });
  auto esp = volume(25, 0.25f, [](Vec3f p) { return p.x; });
  expect_sane(*b, frame_of(step, esp), "step discontinuity");
  expect_sane(*b, frame_of(thin, esp), "one-voxel feature");
  expect_near_reference(*b, frame_of(step, esp), "step discontinuity");
  expect_near_reference(*b, frame_of(thin, esp), "one-voxel feature");
}

TEST_P(HardCasesOnEachBackend, CoulombSingularityAndHugeDynamicRangeInTheColourField) {
  Backend* b = &backend();
  // Guards: the ESP at a nucleus (1/r, here 1e30 and inf at the centre) and a density spanning
  // 30 decades: colour maps must clamp, not overflow into NaN.
  auto sdf = volume(21, 0.25f, [](Vec3f p) { return length(p) - 1.2f; });
  auto esp = volume(21, 0.25f, [](Vec3f p) {
    const float r = length(p);
    return r < 1e-6f ? INFINITY : 1.0f / (r * r * r * r * r * r * 1e-25f);
  });
  expect_sane(*b, frame_of(sdf, esp), "singular ESP");
  expect_near_reference(*b, frame_of(sdf, esp), "singular ESP");
}

TEST(HardCases, EspOfTheBuiltInPathIsFiniteAtAndNextToEveryNucleus) {
  // Guards: sampling the real psi4 ESP at the nuclei, where the Coulomb term peaks.
  for (double t : {0.0, 0.6, 1.0}) {
    auto esp = builtin_scene()->series->esp_at(t);
    auto atoms = builtin_scene()->series->atoms_at(t);
    ASSERT_TRUE(esp.ok() && atoms.ok());
    for (const Atom& a : *atoms) {
      for (double d : {0.0, 0.01, 0.1}) {
        const double v = esp->sample_world(a.pos_bohr + Vec3d{d, 0, 0});
        EXPECT_TRUE(std::isfinite(v)) << "t=" << t << " Z=" << a.z;
        EXPECT_GT(v, 0.0);  // positive at a nucleus
      }
    }
  }
}

TEST(HardCases, InterpolationAtAndBeyondGridBordersIsNanFree) {
  // Guards: trilinear reads at the last index (i + 1 out of range) and at NaN coordinates.
  const GridDims d{3, 2, 4};
  std::vector<float> data(d.count());
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = float(i);
  for (Vec3f u : {Vec3f{2, 1, 3}, Vec3f{2.0001f, 1, 3}, Vec3f{-1e30f, 5, 1e30f},
                  Vec3f{NAN, 0.5f, 0.5f}, Vec3f{INFINITY, -INFINITY, 1}}) {
    const float v = sample_trilinear(data.data(), d, u);
    EXPECT_TRUE(finite_bits(v));
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, float(d.count() - 1));
  }
}

TEST_P(HardCasesOnEachBackend, SurfaceOnTheBorderAndNonOrthogonalGridsRenderSanely) {
  Backend* b = &backend();
  // Guards: an isosurface touching the grid's faces (the ray enters inside the shell) and a
  // sheared grid, where world and index directions differ.
  auto border = volume(19, 0.25f, [](Vec3f p) { return 2.0f - length(p); });  // inside out
  auto sheared = volume(19, 0.25f, [](Vec3f p) { return length(p) - 1.5f; }, {0.3f, -0.2f, 0.25f});
  auto esp = volume(19, 0.25f, [](Vec3f p) { return 0.02f * p.y; });
  auto esp_sheared = volume(19, 0.25f, [](Vec3f p) { return 0.02f * p.y; }, {0.3f, -0.2f, 0.25f});
  expect_sane(*b, frame_of(border, esp), "surface on the border");
  expect_sane(*b, frame_of(sheared, esp_sheared), "non-orthogonal grid");
  expect_near_reference(*b, frame_of(border, esp), "surface on the border");
  expect_near_reference(*b, frame_of(sheared, esp_sheared), "non-orthogonal grid");
}

TEST_P(HardCasesOnEachBackend, AnEdtOnASkewedGridSkipsEmptySpaceWithoutLosingTheSurface) {
  Backend* b = &backend();
  // Guards: on a skewed grid the distance transform overestimates far from the surface by up to
  // 0.92 voxel (DistanceTransform...StaysCloseOnANonOrthogonalGrid), more than skipping's
  // half-voxel margin; a skip that lands past the band's edge would lose shell where rays enter.
  // The SDF here is the backend's EDT of a density, as in a scene.
  const Vec3f shear{0.3f, 0.15f, 0.2f};
  const Vec3f centre{0.3f, 0.2f, 0.1f};
  auto density = volume(
      40, 0.2f, [&](Vec3f p) { return 1e-3f * std::exp(-2.0f * (length(p - centre) - 2.0f)); },
      shear);
  DistanceTransformSettings settings;
  settings.seeds.isovalue = 1e-3f;
  settings.seeds.log_space = true;
  auto sdf = b->make_signed_distance(*density, settings);
  ASSERT_TRUE(sdf.ok()) << sdf.status().to_string();
  auto esp = volume(
      40, 0.2f, [](Vec3f p) { return 0.02f * p.y; }, shear);
  RenderFrame skipping =
      testing::bare_integral(frame_of(std::make_shared<NodeVolume>(**sdf), esp, 64, 48));
  RenderFrame plain = skipping;
  plain.params.march.skip_empty = false;
  const std::vector<float> reference = testing::reference_image(skipping);
  std::vector<testing::ImageDifference> errors;
  std::vector<std::uint64_t> samples;
  for (const RenderFrame* f : {&plain, &skipping}) {
    RenderOutput out;
    ASSERT_TRUE(b->render(*f, {.rgb8 = false, .rgb_float = true}, out).ok());
    errors.push_back(testing::compare_float(out.rgb, reference, 0.1));
    samples.push_back(out.samples);
  }
  std::printf(
      "[ measure  ] %s skewed EDT: against the reference, plain RMSE %.5f max %.4f, "
      "skipping RMSE %.5f max %.4f from %.2fx the samples\n",
      b->describe().c_str(), errors[0].rmse, errors[0].max, errors[1].rmse, errors[1].max,
      double(samples[1]) / double(samples[0]));
  EXPECT_LE(errors[1].rmse, errors[0].rmse * 1.1 + 1e-4) << "skipping lost part of the surface";
  EXPECT_LE(errors[1].max, errors[0].max + 0.02) << "skipping lost part of the surface";
  EXPECT_LT(samples[1], samples[0]) << "and it skipped";
}

TEST_P(HardCasesOnEachBackend, SdfBetweenTimeFramesStaysOneLipschitz) {
  Backend* b = &backend();
  // Guards: sphere tracing on an SDF interpolated in time: the evaluator transforms the
  // interpolated density (not blended distances), so every step stays safe.
  SceneEvaluator ev(builtin_scene(), *b);
  EvalRequest r;
  r.time = 0.55;  // between frames 5 and 6
  auto out = ev.evaluate(r);
  ASSERT_TRUE(out.ok());
  const NodeVolume& sdf = *out->volume(builtin_scene()->geometry);
  const GridDims d = sdf.layout.dims;
  const float h = sdf.layout.geometry.axes.m[0][0];
  double worst = 0;
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i + 1 < d.nx; ++i) {
        const double g = std::fabs(sdf.values()[voxel_index(d, i + 1, j, k)] -
                                   sdf.values()[voxel_index(d, i, j, k)]) /
                         h;
        worst = std::max(worst, g);
      }
  // Exactly 1 for an exact EDT; the sub-voxel seeds' bounded error (0.43 voxel) allows a
  // little more between two neighbours.
  EXPECT_LE(worst, 1.45) << b->describe();
}

TEST(HardCases, ANucleusExactlyOnAGridPointSamplesItsOwnValue) {
  // Guards: an atom centre at an integer index (fractional weights exactly 0 and 1).
  auto density = builtin_scene()->series->density_at(0.0);
  ASSERT_TRUE(density.ok());
  const Grid& g = density->grid;
  // At an integer index the weights are exactly 0 and 1: the voxel's own value, bit for bit.
  EXPECT_EQ(sample_trilinear(density->values.data(), g.dims, Vec3d{28, 24, 22}),
            density->at(28, 24, 22));
  // Through world space (the series' world grid has an origin no binary fraction holds) the
  // round trip leaves a weight of order 1e-15.
  const Vec3d p = g.world_from_voxel(28, 24, 22);
  EXPECT_NEAR(density->sample_world(p), density->at(28, 24, 22),
              1e-12 * std::fabs(density->at(28, 24, 22)));
}

float round_to_half(float v) {
  int e = 0;
  std::frexp(std::fabs(v), &e);
  const float quantum = std::ldexp(1.0f, std::max(e - 1, -14) - 10);
  return std::copysign(std::nearbyint(std::fabs(v) / quantum) * quantum, v);
}

TEST(HardCases, DensityAtHalfPrecisionKeepsThe0001Isosurface) {
  // Guards: six decades of density (1e-6 .. 90 e/bohr^3) in 16-bit floats: the 0.001 au value
  // sits in half's normal range (spacing 2^-20), so the surface must not move.
  auto cpu = make_cpu_backend();
  auto density = builtin_scene()->series->density_at(0.3);
  ASSERT_TRUE(density.ok());
  const VolumeLayout layout = volume_layout(density->grid);
  std::vector<float> full(density->values.begin(), density->values.end()), half = full;
  for (float& v : half) v = round_to_half(v);
  DistanceTransformSettings s;
  s.seeds.isovalue = 0.001f;
  std::vector<float> a, b;
  ASSERT_TRUE(cpu->signed_distance(layout, full, s, a).ok());
  ASSERT_TRUE(cpu->signed_distance(layout, half, s, b).ok());
  const float voxel = layout.geometry.axes.m[0][0];
  double worst = 0, sum = 0;
  int count = 0, flipped = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::fabs(a[i]) >= 2 * voxel) continue;
    const double e = std::fabs(a[i] - b[i]) / voxel;
    worst = std::max(worst, e);
    sum += e;
    ++count;
    // Inside stays inside except within a hair of the surface.
    if ((a[i] < 0) != (b[i] < 0) && std::fabs(a[i]) > 0.01f * voxel) ++flipped;
  }
  EXPECT_EQ(flipped, 0);
  EXPECT_LT(sum / count, 0.01);  // mean shift, voxels
  EXPECT_LT(worst, 0.1);         // largest shift: a seed moved to the neighbouring voxel pair
}

TEST(HardCases, FloatTransmittanceStaysWithinToleranceOfDoubleOverAMillionTinySteps) {
  // Guards: accumulated rounding in front-to-back compositing at 1e-4-voxel steps.
  Accumulator acc;
  double t_double = 1.0, c_double = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const float a = step_opacity(0.8f, 2.5e-6f);
    acc.add({0.5f, 0.5f, 0.5f}, a);
    const double ad = -std::expm1(-0.8 * 2.5e-6);
    c_double += t_double * ad * 0.5;
    t_double *= 1.0 - ad;
  }
  // Stated tolerance: 1e-5 absolute after a million samples.
  EXPECT_NEAR(acc.transmittance, t_double, 1e-5);
  EXPECT_NEAR(acc.colour().x, c_double, 1e-5);
}

TEST(HardCases, FloatTrilinearStaysWithinToleranceOfDoubleOnHugeDynamicRange) {
  // Guards: float interpolation of densities from 1e-20 to 1e2 against a double reference.
  const GridDims d{8, 8, 8};
  std::vector<float> f(d.count());
  std::vector<double> g(d.count());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ex(-20, 2);
  for (std::size_t i = 0; i < f.size(); ++i) {
    g[i] = std::pow(10.0, ex(rng));
    f[i] = float(g[i]);
  }
  std::uniform_real_distribution<double> u(0, 7);
  for (int n = 0; n < 1000; ++n) {
    const Vec3d p{u(rng), u(rng), u(rng)};
    const double exact = sample_trilinear(g.data(), d, p);
    const float approx = sample_trilinear(f.data(), d, vec_cast<float>(p));
    // Stated tolerance: a few float ulps of the largest corner of the cell (the interpolant's
    // terms), plus the position's own rounding to float.
    double corner = 0;
    for (int c = 0; c < 8; ++c) {
      const int i = std::min(int(p.x) + (c & 1), 7), j = std::min(int(p.y) + ((c >> 1) & 1), 7),
                k = std::min(int(p.z) + ((c >> 2) & 1), 7);
      corner = std::max(corner, g[voxel_index(d, i, j, k)]);
    }
    EXPECT_NEAR(approx, exact, 4e-7 * 16 * corner);
  }
}

}  // namespace
}  // namespace hvc
