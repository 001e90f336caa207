// Node batches (Backend::begin_node_batch): the operations of one evaluation queued as one unit,
// on CUDA one graph per time change. What a batch makes equals what the same operations make one
// by one; a scene's later time changes update its graph in place rather than instantiate
// another; a batch that is dropped leaves volumes that say so, and the next batch works; a
// volume read before its batch is submitted is an error, not a wrong answer; and another
// thread's operations wait for the batch rather than interleave with it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>

#include "core/backend/backends.h"
#include "core/backend/node_volumes.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "core/render/render_support.h"
#include "core/scene/evaluator.h"

namespace hvc {
namespace {

using testing::small_layout;
using testing::two_centre_density;

const std::vector<SdfPrimitive> kBalls = {{{-0.6f, 0, 0}, {-0.6f, 0, 0}, 0.4f},
                                          {{0.7f, 0.2f, 0}, {0.7f, 0.2f, 0}, 0.3f}};
const std::vector<SdfPrimitive> kStick = {{{-0.6f, 0, 0}, {0.7f, 0.2f, 0}, 0.1f}};

// A chain like a time change's: a surface from a host field, balls and a stick, their union
// (whose first step, an intermediate volume, is dropped on the way), its extinction and light.
struct Chain {
  VolumePtr surface, both, lit;
};
Chain run_chain(Backend& b) {
  const VolumeLayout l = small_layout();
  DistanceTransformSettings settings;
  settings.seeds.isovalue = 0.05f;
  settings.seeds.log_space = true;
  TransferFunctionParams tf;
  tf.surface_extinction = 6.0f;
  Chain c;
  auto check = [](auto made, const char* what) {
    EXPECT_TRUE(made.ok()) << what << ": " << made.status().to_string();
    return made.ok() ? *made : nullptr;
  };
  c.surface =
      check(b.make_signed_distance(NodeVolume(l, two_centre_density(l)), settings), "surface");
  const VolumePtr balls = check(b.make_primitives(l, kBalls, grid_diagonal(l)), "balls");
  const VolumePtr stick = check(b.make_primitives(l, kStick, grid_diagonal(l)), "stick");
  if (!c.surface || !balls || !stick) return c;
  VolumePtr overlay =
      check(b.make_combination(SdfCombine::kUnion, 0.0f, *balls, *stick), "balls and stick");
  if (!overlay) return c;
  c.both = check(b.make_combination(SdfCombine::kSmoothUnion, 0.3f, *c.surface, *overlay), "both");
  overlay.reset();  // dropped before the batch is submitted
  if (!c.both) return c;
  const VolumePtr sigma = check(b.make_extinction(*c.both, l, {1, 1, 1}, tf), "extinction");
  if (sigma) c.lit = check(b.make_transmittance(*sigma, {0.3f, -0.4f, 0.87f}), "light");
  return c;
}

// On CUDA the batches under test are graphs (BackendOptions::cuda_node_graph, off by default);
// the fixture's own backend launches op by op, the baseline they are compared with.
// `values` against the same primitives voxelised outside any batch.
void expect_voxelised(Backend& b, const VolumeLayout& l, const std::vector<float>& values,
                      const std::vector<SdfPrimitive>& primitives) {
  std::vector<float> expected;
  ASSERT_TRUE(b.voxelise_primitives(l, primitives, grid_diagonal(l), expected).ok());
  EXPECT_EQ(values, expected);
}

// A batch left open with the balls made in it (null members where that failed).
struct OpenBatch {
  std::unique_ptr<Backend::NodeBatch> batch;
  VolumePtr balls;
};
OpenBatch open_with_balls(Backend& b, const VolumeLayout& l) {
  OpenBatch open;
  auto batch = b.begin_node_batch();
  EXPECT_TRUE(batch.ok()) << batch.status().to_string();
  if (!batch.ok()) return open;
  open.batch = std::move(batch).value();
  auto balls = b.make_primitives(l, kBalls, grid_diagonal(l));
  EXPECT_TRUE(balls.ok()) << balls.status().to_string();
  if (balls.ok()) open.balls = *balls;
  return open;
}

class NodeBatches : public testing::OnEveryRenderPath {
 protected:
  void SetUp() override {
    OnEveryRenderPath::SetUp();
    if (IsSkipped() || !has_device()) return;
    BackendOptions options = testing::cuda_software_filter();
    options.cuda_node_graph = true;
    auto made = make_backend(BackendKind::kCuda, options);
    ASSERT_TRUE(made.ok()) << made.status().to_string();
    graphed_ = std::move(made).value();
  }
  bool has_device() const { return GetParam() == "cuda"; }
  Backend& batching() { return graphed_ ? *graphed_ : backend(); }

 private:
  std::unique_ptr<Backend> graphed_;
};
HVC_ON_EVERY_BACKEND(NodeBatches);

TEST_P(NodeBatches, ABatchMakesWhatTheSameOperationsMakeOneByOne) {
  Backend& b = batching();
  auto batch = b.begin_node_batch();
  ASSERT_TRUE(batch.ok()) << batch.status().to_string();
  const Chain batched = run_chain(b);
  ASSERT_TRUE((*batch)->submit().ok());
  const Chain one_by_one = run_chain(b);
  ASSERT_TRUE(batched.lit && one_by_one.lit);
  for (const auto& [a, c, what] : {std::tuple{batched.surface, one_by_one.surface, "surface"},
                                   {batched.both, one_by_one.both, "union"},
                                   {batched.lit, one_by_one.lit, "light"}}) {
    ASSERT_TRUE(a->wait_ready().ok()) << what;
    EXPECT_EQ(a->resident() != nullptr, has_device()) << what;
    EXPECT_EQ(a->values(), c->values()) << what;
  }
  if (has_device()) {
    const Backend::NodeGraphCounters n = b.node_graph_counters();
    EXPECT_EQ(n.launched, 1u);
    EXPECT_EQ(n.instantiated, 1u);
    EXPECT_GT(b.last_kernel_ms(), 0.0) << "the graph's device time";
  }
}

TEST_P(NodeBatches, LaterTimeChangesOfAScenesChainUpdateItsGraphInPlace) {
  if (!has_device()) GTEST_SKIP() << "batches are graphs only on a device";
  auto scene = testing::builtin_scene();
  SceneEvaluator graphed(scene, batching()), launched(scene, backend());
  // Times between the first two frames: the fields are warped, so every change has one shape.
  const double t0 = scene->series->time_of_frame(0), t1 = scene->series->time_of_frame(1);
  const int changes = 4;
  for (int c = 0; c < changes; ++c) {
    EvalRequest r;
    r.time = t0 + (t1 - t0) * (c + 1) / (changes + 2.0);
    auto a = graphed.evaluate(r);
    auto e = launched.evaluate(r);
    ASSERT_TRUE(a.ok() && e.ok()) << a.status().to_string() << e.status().to_string();
    ASSERT_EQ(a->volumes.size(), e->volumes.size());
    for (const auto& [node, volume] : a->volumes) {
      EXPECT_EQ(volume->values(), e->volumes.at(node)->values())
          << scene->nodes[static_cast<std::size_t>(node)].id << " at t=" << r.time;
    }
  }
  EXPECT_EQ(graphed.counters().evaluations, launched.counters().evaluations);
  const Backend::NodeGraphCounters n = batching().node_graph_counters();
  EXPECT_EQ(n.launched, static_cast<std::uint64_t>(changes));
  EXPECT_EQ(n.instantiated, 1u);
  EXPECT_EQ(n.updated, static_cast<std::uint64_t>(changes - 1));
  const Backend::NodeGraphCounters none = backend().node_graph_counters();
  EXPECT_EQ(none.launched, 0u) << "by default a batch launches as it goes";
}

TEST_P(NodeBatches, ADroppedBatchsVolumesSayTheyWereNeverMadeAndTheNextBatchWorks) {
  Backend& b = batching();
  const VolumeLayout l = small_layout();
  VolumeLayout other = l;
  other.dims.nx -= 1;
  VolumePtr made;
  {
    auto batch = b.begin_node_batch();
    ASSERT_TRUE(batch.ok());
    auto balls = b.make_primitives(l, kBalls, grid_diagonal(l));
    ASSERT_TRUE(balls.ok());
    made = *balls;
    auto smaller = b.make_primitives(other, kStick, grid_diagonal(other));
    ASSERT_TRUE(smaller.ok());
    auto mismatched = b.make_combination(SdfCombine::kUnion, 0.0f, *made, **smaller);
    EXPECT_FALSE(mismatched.ok()) << "grids of different sizes";
  }  // dropped, as an evaluation that fails drops it
  const Status ready = made->wait_ready();
  if (has_device()) {
    EXPECT_FALSE(ready.ok());
    EXPECT_NE(ready.message().find("dropped"), std::string::npos) << ready.to_string();
  } else {
    EXPECT_TRUE(ready.ok()) << "the CPU made it as it was called";
  }
  auto batch = b.begin_node_batch();
  ASSERT_TRUE(batch.ok()) << batch.status().to_string();
  auto again = b.make_primitives(l, kBalls, grid_diagonal(l));
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE((*batch)->submit().ok());
  expect_voxelised(b, l, (*again)->values(), kBalls);
}

TEST_P(NodeBatches, AVolumeReadBeforeItsBatchIsSubmittedIsAnErrorNotAWrongAnswer) {
  Backend& b = batching();
  const VolumeLayout l = small_layout();
  auto [batch, balls] = open_with_balls(b, l);
  ASSERT_TRUE(batch && balls);
  std::vector<ValueRange> ranges;
  const Status early = balls->wait_ready();
  const Status summary = b.summarise_bricks(*balls, brick_grid(l.dims, 8), ranges);
  const auto nested = b.begin_node_batch();
  if (has_device()) {
    EXPECT_FALSE(early.ok());
    EXPECT_NE(early.message().find("before the node batch"), std::string::npos)
        << early.to_string();
    EXPECT_FALSE(summary.ok()) << "a summary waits for its result";
    EXPECT_NE(summary.message().find("node batch"), std::string::npos) << summary.to_string();
    EXPECT_FALSE(nested.ok()) << "one batch at a time on a thread";
  } else {
    EXPECT_TRUE(early.ok() && summary.ok() && nested.ok()) << "the CPU runs operations at once";
  }
  ASSERT_TRUE(batch->submit().ok());
  EXPECT_TRUE(balls->wait_ready().ok());
  expect_voxelised(b, l, balls->values(), kBalls);
  EXPECT_FALSE(batch->submit().ok()) << "a batch is submitted once";
}

TEST_P(NodeBatches, AnotherThreadsOperationWaitsForAnOpenBatchThenRuns) {
  Backend& b = batching();
  const VolumeLayout l = small_layout();
  auto [batch, inside] = open_with_balls(b, l);
  ASSERT_TRUE(batch && inside);
  auto other = std::async(std::launch::async, [&] {
    auto v = b.make_primitives(l, kStick, grid_diagonal(l));
    return v.ok() ? (*v)->values() : std::vector<float>{};
  });
  if (has_device()) {
    // The batch holds the node stream: the other thread's operation cannot join its graph.
    EXPECT_EQ(other.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout);
  }
  ASSERT_TRUE(batch->submit().ok());
  expect_voxelised(b, l, other.get(), kStick);
  expect_voxelised(b, l, inside->values(), kBalls);
}

}  // namespace
}  // namespace hvc
