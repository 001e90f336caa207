// Numerically hard renderer inputs, on every backend: each asserts finite, bounded, sensible
// output (not merely no crash), says what it guards against, and compares its bare integral
// with the independent reference (tests/core/render/reference_integrator.h) within a stated
// tolerance.
#include <gtest/gtest.h>

#include "core/backend/backends.h"
#include "core/render/reference_integrator.h"
#include "core/render/render_support.h"
#include "core/render/renderer.h"

namespace hvc {
namespace {

using testing::builtin_scene;
using testing::builtin_variant;
using testing::expect_finite_in_range;
using testing::framed_request;

// Mean brightness of a float image; the background is about 0.067.
double mean(const std::vector<float>& rgb) {
  double s = 0;
  for (float v : rgb) s += v;
  return s / double(rgb.size());
}

StatusOr<RenderedImage> render_on(Backend& b, std::shared_ptr<const Scene> scene,
                                  const RenderRequest& r) {
  SceneRenderer renderer(std::move(scene), b);
  return renderer.render(r);
}

// The request's frame on b (its preset's step, skipping and termination), bare integral only,
// against the reference.
void expect_scene_near_reference(Backend& b, std::shared_ptr<const Scene> scene, RenderRequest r,
                                 const std::string& what, testing::ReferenceTolerance tol = {}) {
  hvcast::v1::Effects bare;
  bare.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
  r.effects = bare;
  SceneRenderer renderer(std::move(scene), b);
  auto frame = renderer.prepare(r);
  ASSERT_TRUE(frame.ok()) << frame.status().to_string();
  testing::expect_near_reference(b, *frame, what, tol);
}

class RendererHardCasesOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_RENDER_PATH(RendererHardCasesOnEachBackend);

TEST_P(RendererHardCasesOnEachBackend, CameraInsideTheVolumeSeesTheMoleculeFromWithin) {
  Backend* b = &backend();
  // Guards: rays that start inside the box (t_enter = 0), inside the density shell.
  RenderRequest r = framed_request(*builtin_scene(), 32, 24);
  r.camera.eye = {0.0, 0.0, 1.2};  // inside the molecule's 0.001 au surface, above the C atom
  r.camera.target = {0.0, 0.0, 0.0};
  auto img = render_on(*b, builtin_scene(), r);
  ASSERT_TRUE(img.ok()) << img.status().to_string();
  expect_finite_in_range(img->pixels, "camera inside the volume, " + b->describe());
  EXPECT_GT(mean(img->pixels.rgb), 0.1);  // the shell around the eye is visible
  expect_scene_near_reference(*b, builtin_scene(), r, "camera inside the volume");
}

TEST_P(RendererHardCasesOnEachBackend, CameraInsideAnAtomSphereLooksOutThroughIt) {
  Backend* b = &backend();
  // Guards: sphere tracing that starts at a negative distance (inside a ball).
  auto atoms = builtin_scene()->series->atoms_at(0.0);
  ASSERT_TRUE(atoms.ok());
  RenderRequest r = framed_request(*builtin_scene(), 32, 24);
  r.camera.eye = (*atoms)[1].pos_bohr;  // the C nucleus: also the ESP singularity
  r.camera.target = (*atoms)[2].pos_bohr;
  auto img = render_on(*b, builtin_scene(), r);
  ASSERT_TRUE(img.ok()) << img.status().to_string();
  expect_finite_in_range(img->pixels, "camera inside an atom sphere, " + b->describe());
  expect_scene_near_reference(*b, builtin_scene(), r, "camera at a nucleus");
}

TEST_P(RendererHardCasesOnEachBackend, ExtremelySmallAndLargeStepsStayFiniteAndAlike) {
  Backend* b = &backend();
  // Guards: opacity correction at 1e-4 and 10 voxels, and loops that must still end.
  RenderRequest r = framed_request(*builtin_scene(), 8, 6);
  QualitySettings q = quality_settings(QualityPreset::kFinal);
  q.step_voxels = 1e-4f;
  r.settings = q;
  auto tiny = render_on(*b, builtin_scene(), r);
  q.step_voxels = 10.0f;
  r.settings = q;
  auto huge = render_on(*b, builtin_scene(), r);
  ASSERT_TRUE(tiny.ok() && huge.ok());
  expect_finite_in_range(tiny->pixels, "step 1e-4 voxel, " + b->describe());
  expect_finite_in_range(huge->pixels, "step 10 voxels, " + b->describe());
  // Opacity correction keeps the character: a coarse step is blurrier, not brighter or black.
  EXPECT_NEAR(mean(huge->pixels.rgb), mean(tiny->pixels.rgb), 0.1);
  q.step_voxels = 1e-4f;
  r.settings = q;
  expect_scene_near_reference(*b, builtin_scene(), r, "step 1e-4 voxel", {0.002, 0.01});
  // The shell is 4 voxels thick: a 10-voxel step lands in it or past it depending on the
  // pixel, so single pixels may be off by half the range; the image as a whole may not.
  q.step_voxels = 10.0f;
  r.settings = q;
  expect_scene_near_reference(*b, builtin_scene(), r, "step 10 voxels", {0.09, 0.6});
}

TEST_P(RendererHardCasesOnEachBackend, OpacityNearZeroShowsTheBackgroundAndNearOneAnOpaqueSurface) {
  Backend* b = &backend();
  auto with_extinction = [](double sigma) {
    return builtin_variant([sigma](hvcast::v1::Scene& s) {
      testing::find_node(s, "tf")->mutable_transfer_function()->set_surface_extinction(sigma);
      s.mutable_effects()->set_balls_and_sticks(false);
    });
  };
  RenderRequest r = framed_request(*builtin_scene(), 32, 24);
  auto faint = render_on(*b, with_extinction(1e-6), r);
  auto solid = render_on(*b, with_extinction(1e4), r);
  ASSERT_TRUE(faint.ok() && solid.ok());
  expect_finite_in_range(faint->pixels, "opacity near 0, " + b->describe());
  expect_finite_in_range(solid->pixels, "opacity near 1, " + b->describe());
  for (std::size_t i = 0; i < faint->pixels.rgb.size(); ++i) {
    ASSERT_NEAR(faint->pixels.rgb[i], 0.07f, 0.02f);  // background only
  }
  // The opaque shell covers the molecule's silhouette: a good share of the image.
  std::size_t covered = 0;
  for (std::size_t i = 0; i < solid->pixels.rgb.size(); i += 3) {
    covered += std::fabs(solid->pixels.rgb[i] - faint->pixels.rgb[i]) > 0.05f ? 1 : 0;
  }
  EXPECT_GT(double(covered) / double(solid->pixels.rgb.size() / 3), 0.1);
  expect_scene_near_reference(*b, with_extinction(1e-6), r, "opacity near 0");
  // Opaque at the first sample: where the surface lies within a step is the error.
  expect_scene_near_reference(*b, with_extinction(1e4), r, "opacity near 1", {0.03, 0.5});
}

TEST_P(RendererHardCasesOnEachBackend, EmptyAndFullIsosurfacesRenderFiniteImages) {
  Backend* b = &backend();
  // Guards: an SDF that is +diagonal everywhere (nothing to see, skipping jumps the whole box)
  // and -diagonal everywhere (the whole box is interior).
  auto with_isovalue = [](double iso) {
    return builtin_variant([iso](hvcast::v1::Scene& s) {
      testing::find_node(s, "surface")->mutable_distance_transform()->set_isovalue(iso);
    });
  };
  RenderRequest r = framed_request(*builtin_scene(), 32, 24);
  auto empty = render_on(*b, with_isovalue(1e6), r);
  auto full = render_on(*b, with_isovalue(1e-30), r);
  ASSERT_TRUE(empty.ok() && full.ok()) << empty.status().to_string();
  expect_finite_in_range(empty->pixels, "empty isosurface, " + b->describe());
  expect_finite_in_range(full->pixels, "full isosurface, " + b->describe());
  expect_scene_near_reference(*b, with_isovalue(1e6), r, "empty isosurface");
  expect_scene_near_reference(*b, with_isovalue(1e-30), r, "full isosurface");
}

TEST_P(RendererHardCasesOnEachBackend, AxisAlignedOrthographicRaysInTheFacePlanesStayFinite) {
  Backend* b = &backend();
  // Guards: orthographic rays with two zero direction components, some of them exactly in the
  // grid's face planes (0 * inf in a naive slab test).
  const Grid& g = builtin_scene()->series->grid();
  RenderRequest r = framed_request(*builtin_scene(), 57, 49);
  const Vec3d lo = g.origin();
  r.camera.eye = {lo.x + 7.0, lo.y + 6.0, 30.0};
  r.camera.target = {lo.x + 7.0, lo.y + 6.0, 0.0};
  r.camera.up = {0, 1, 0};
  r.camera.orthographic = true;
  // 12.25 bohr over 49 rows (57 columns): the edge pixel centres fall exactly on the faces.
  r.camera.ortho_height = 12.25;
  auto img = render_on(*b, builtin_scene(), r);
  ASSERT_TRUE(img.ok()) << img.status().to_string();
  expect_finite_in_range(img->pixels, "axis-aligned orthographic, " + b->describe());
  expect_scene_near_reference(*b, builtin_scene(), r, "axis-aligned orthographic");
}

TEST(RendererHardCases, DegenerateCamerasAreRefused) {
  auto cpu = make_cpu_backend();
  RenderRequest r = framed_request(*builtin_scene(), 16, 12);
  r.camera.up = r.camera.target - r.camera.eye;
  EXPECT_NE(render_on(*cpu, builtin_scene(), r).status().message().find("parallel"),
            std::string::npos);
  r = framed_request(*builtin_scene(), 16, 12);
  r.camera.eye = r.camera.target;
  EXPECT_NE(render_on(*cpu, builtin_scene(), r).status().message().find("coincide"),
            std::string::npos);
  r = framed_request(*builtin_scene(), 16, 12);
  r.camera.fov_deg = 0;
  EXPECT_NE(render_on(*cpu, builtin_scene(), r).status().message().find("field of view"),
            std::string::npos);
}

TEST_P(RendererHardCasesOnEachBackend, ExtremeFieldsOfViewRenderFiniteImages) {
  Backend* b = &backend();
  for (double fov : {0.01, 179.0}) {
    RenderRequest r = framed_request(*builtin_scene(), 16, 12);
    r.camera.fov_deg = fov;
    auto img = render_on(*b, builtin_scene(), r);
    ASSERT_TRUE(img.ok()) << img.status().to_string();
    expect_finite_in_range(img->pixels, "fov " + std::to_string(fov) + ", " + b->describe());
    expect_scene_near_reference(*b, builtin_scene(), r, "fov " + std::to_string(fov));
  }
}

}  // namespace
}  // namespace hvc
