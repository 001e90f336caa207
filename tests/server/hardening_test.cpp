// One client never harms another: batch work does not stall live views, costly requests are
// refused up front, and the API says what its defaults are. Against a real server over gRPC.
#include <gtest/gtest.h>

#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <thread>

#include "core/data/builtin.h"
#include "server/server_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::camera_update;
using testing::framing;
using testing::set_deadline;
using testing::small_image;
using testing::StreamReader;
using testing::TestServer;
namespace v1 = hvcast::v1;

// Keeps a session's camera moving, as a user dragging would, until stopped.
class Dragger {
 public:
  explicit Dragger(StreamReader& r)
      : thread_([this, &r] {
          for (std::uint64_t seq = 2; !stop_; ++seq) {
            if (!r.stream->Write(camera_update(seq, double(seq % 360)))) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(8));
          }
        }) {}
  ~Dragger() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(Fairness, AnInteractiveSessionKeepsGettingFramesWhileALargeBatchFrameRenders) {
  TestServer server;
  auto stub = server.stub();
  StreamReader live;
  live.open(*stub, testing::attach_private());
  ASSERT_TRUE(live.wait_for([&] { return live.frames > 0; }));
  Dragger drag(live);

  // A 4K final frame takes over a second on two cores: before the lanes, the live session got
  // no frame at all while it rendered.
  v1::FrameRequest big;
  big.set_scene("hcn-hnc");
  big.set_time(0.3);
  *big.mutable_camera() = framing();
  *big.mutable_image() = small_image(3840, 2160, v1::FINAL);
  std::atomic<int> frames_at_end{-1};
  const int frames_at_start = live.frames.load();
  auto batch = std::async(std::launch::async, [&] {
    grpc::ClientContext ctx;
    set_deadline(ctx, 120);
    v1::Frame f;
    const grpc::Status s = stub->RenderFrame(&ctx, big, &f);
    frames_at_end = live.frames.load();
    return s;
  });
  const grpc::Status s = batch.get();
  ASSERT_TRUE(s.ok()) << s.error_message();
  const int during = frames_at_end - frames_at_start;
  std::printf("live frames while the 4K frame rendered: %d\n", during);
  EXPECT_GE(during, 10);
  live.close();
}

TEST(Fairness, AFrameOverTheCostLimitIsRefusedUpFrontNamingTheLimit) {
  TestServer server;
  auto stub = server.stub();
  v1::FrameRequest req;
  req.set_scene("hcn-hnc");
  *req.mutable_camera() = framing();
  *req.mutable_image() = small_image(3840, 2160, v1::REFERENCE);
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  v1::Frame f;
  const auto started = std::chrono::steady_clock::now();
  const grpc::Status s = stub->RenderFrame(&ctx, req, &f);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("3840x2160 reference"), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("limit"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));

  // A session whose still view would refine past the limit is refused at attach.
  server::ServerConfig tight;
  tight.max_frame_samples = 1e5;  // under a 64x48 draft frame of the built-in grid
  TestServer small(tight);
  auto stub2 = small.stub();
  StreamReader r;
  r.open(*stub2, testing::attach_private());
  r.close();
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED)
      << r.status.error_message();
}

TEST(RequestDefaults, AnAbsentImageIs640x480AtTheRequestsOwnDefaultQuality) {
  TestServer server;
  auto stub = server.stub();
  v1::FrameRequest req;
  req.set_scene("hcn-hnc");
  *req.mutable_camera() = framing();
  grpc::ClientContext ctx;
  set_deadline(ctx, 30);
  v1::Frame f;
  ASSERT_TRUE(stub->RenderFrame(&ctx, req, &f).ok());
  EXPECT_EQ(f.width(), 640);
  EXPECT_EQ(f.height(), 480);
  EXPECT_EQ(f.quality(), v1::FINAL);  // a still frame

  v1::ClientUpdate attach = testing::attach_private();
  attach.mutable_attach()->clear_image();
  StreamReader r;
  r.open(*stub, attach);
  ASSERT_TRUE(r.wait_for([&] { return r.frames > 0; }));
  r.close();
  EXPECT_TRUE(r.status.ok()) << r.status.error_message();
}

TEST(RequestDefaults, AZeroSideOrAnUnknownEnumIsRefusedNamingTheField) {
  TestServer server;
  auto stub = server.stub();
  auto refused = [&](const v1::FrameRequest& req) {
    grpc::ClientContext ctx;
    set_deadline(ctx, 10);
    v1::Frame f;
    return stub->RenderFrame(&ctx, req, &f);
  };
  v1::FrameRequest req;
  req.set_scene("hcn-hnc");
  *req.mutable_camera() = framing();
  req.mutable_image()->set_quality(v1::DRAFT);  // present, but no size
  grpc::Status s = refused(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("image.width must be in 1.."), std::string::npos)
      << s.error_message();

  *req.mutable_image() = small_image(32, 24);
  req.mutable_effects()->set_set(true);
  req.mutable_effects()->mutable_effects()->set_optical_model(
      static_cast<v1::Effects::OpticalModel>(7));
  s = refused(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("effects.effects.optical_model: unknown value 7"),
            std::string::npos)
      << s.error_message();

  req.clear_effects();
  req.mutable_image()->set_quality(static_cast<v1::Quality>(9));
  s = refused(req);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("image.quality: unknown value 9"), std::string::npos);
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

v1::SessionTokens create_shared(v1::HvcastService::Stub& stub) {
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  *create.mutable_image() = small_image();
  v1::SessionTokens tokens;
  const grpc::Status s = stub.CreateSession(&ctx, create, &tokens);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return tokens;
}

v1::ClientUpdate join(const v1::SessionTokens& t, const std::string& token,
                      bool take_over = false) {
  v1::ClientUpdate u;
  u.set_client_sequence(1);
  u.mutable_attach()->set_session_id(t.session_id());
  u.mutable_attach()->set_token(token);
  u.mutable_attach()->set_take_over(take_over);
  return u;
}

TEST(SharedSessions, ASecondPresenterIsRefusedUnlessItTakesOverAndThenTheFirstIsDemotedAndTold) {
  TestServer server;
  auto stub = server.stub();
  const v1::SessionTokens t = create_shared(*stub);
  StreamReader first, viewer;
  first.open(*stub, join(t, t.presenter_token()));
  ASSERT_TRUE(first.wait_for([&] { return first.frames > 0; }));
  viewer.open(*stub, join(t, t.viewer_token()));
  ASSERT_TRUE(viewer.wait_for([&] { return viewer.frames > 0; }));

  StreamReader second;
  second.open(*stub, join(t, t.presenter_token()));
  second.close();
  EXPECT_EQ(second.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(second.status.error_message().find("take_over"), std::string::npos);

  StreamReader taker;
  taker.open(*stub, join(t, t.presenter_token(), true));
  ASSERT_TRUE(taker.wait_for([&] { return taker.frames > 0; }));
  // The first presenter now watches: told so, and its camera updates no longer drive.
  ASSERT_TRUE(first.wait_for([&] {
    std::lock_guard<std::mutex> lock(first.mutex);
    return !first.roles.empty() && first.roles.back() == "viewer";
  }));
  taker.close();  // the presenter leaves: the viewers are told
  ASSERT_TRUE(viewer.wait_for([&] {
    std::lock_guard<std::mutex> lock(viewer.mutex);
    return std::count(viewer.roles.begin(), viewer.roles.end(), "viewer") >= 3;
  }));
  viewer.close();
  first.close();
  EXPECT_TRUE(viewer.status.ok()) << viewer.status.error_message();
}

// A gateway names the browser it calls for; each browser has its own quota, and the gateway's
// host a bound over all of them.
TEST(SharedSessions, CallsOnBehalfOfBrowsersCountPerBrowserAndTogetherPerHost) {
  server::ServerConfig config;
  config.max_unattached_per_client = 2;
  config.max_unattached_per_host = 5;
  TestServer server(config);
  auto stub = server.stub();
  auto create_for = [&](const std::string& browser) {
    grpc::ClientContext ctx;
    if (!browser.empty()) ctx.AddMetadata("hvcast-on-behalf-of", browser);
    v1::CreateSessionRequest create;
    create.set_scene("hcn-hnc");
    v1::SessionTokens tokens;
    return stub->CreateSession(&ctx, create, &tokens);
  };
  EXPECT_TRUE(create_for("192.0.2.1").ok());
  EXPECT_TRUE(create_for("192.0.2.1").ok());
  const grpc::Status third = create_for("192.0.2.1");
  EXPECT_EQ(third.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << third.error_message();
  EXPECT_TRUE(create_for("192.0.2.2").ok()) << "another browser has its own quota";
  EXPECT_TRUE(create_for("192.0.2.2").ok());
  EXPECT_TRUE(create_for("").ok()) << "the host's own calls, as before";
  const grpc::Status over_host = create_for("192.0.2.3");
  EXPECT_EQ(over_host.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(over_host.error_message().find("for one host is 5"), std::string::npos)
      << over_host.error_message();
  const grpc::Status bad = create_for(std::string(65, 'b'));
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(bad.error_message().find("hvcast-on-behalf-of"), std::string::npos);
}

TEST(SharedSessions, SessionsNobodyJoinsExpireFastAndCountAgainstTheirCreator) {
  server::ServerConfig config;
  config.unattached_session_ms = 300;
  config.max_unattached_per_client = 2;
  TestServer server(config);
  auto stub = server.stub();
  create_shared(*stub);
  create_shared(*stub);
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  v1::SessionTokens tokens;
  const grpc::Status third = stub->CreateSession(&ctx, create, &tokens);
  EXPECT_EQ(third.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(third.error_message().find("not been joined"), std::string::npos);
  // Unjoined, they end soon and free their slots; an interactive stream still gets in at once.
  StreamReader r;
  r.open(*stub, testing::attach_private());
  ASSERT_TRUE(r.wait_for([&] { return r.frames > 0; }));
  r.close();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  grpc::ClientContext again;
  EXPECT_TRUE(stub->CreateSession(&again, create, &tokens).ok());
}

TEST(Echo, AnEnormousNameComesBackAsNotFoundWithABoundedPrefix) {
  TestServer server;
  auto stub = server.stub();
  v1::FrameRequest req;
  req.set_scene(std::string(8000, 'x'));
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  v1::Frame f;
  const grpc::Status s = stub->RenderFrame(&ctx, req, &f);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << s.error_message().size();
  EXPECT_LT(s.error_message().size(), 400u);
  EXPECT_NE(s.error_message().find("(8000 characters)"), std::string::npos) << s.error_message();
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// The built-in scene's JSON under another name (its series stays builtin:hcn-hnc).
std::string scene_json(const std::string& name) {
  std::ifstream in(builtin_data_dir() + "/scenes/hcn-hnc.json");
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  json.replace(json.find("\"hcn-hnc\""), 9, "\"" + name + "\"");
  return json;
}

grpc::Status load(v1::HvcastService::Stub& stub, const std::string& name) {
  grpc::ClientContext ctx;
  set_deadline(ctx, 30);
  v1::LoadSceneRequest req;
  req.set_json(scene_json(name));
  v1::SceneDescription d;
  return stub.LoadScene(&ctx, req, &d);
}

grpc::Status unload(v1::HvcastService::Stub& stub, const std::string& name) {
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  v1::UnloadSceneRequest req;
  req.set_scene(name);
  v1::UnloadSceneResponse r;
  return stub.UnloadScene(&ctx, req, &r);
}

std::set<std::string> served(v1::HvcastService::Stub& stub) {
  grpc::ClientContext ctx;
  v1::ListScenesResponse list;
  EXPECT_TRUE(stub.ListScenes(&ctx, {}, &list).ok());
  std::set<std::string> names;
  for (const auto& s : list.scenes()) names.insert(s.name());
  return names;
}

TEST(SceneMemory, LoadsAreBoundedIdleScenesGoFirstAndScenesUnload) {
  server::ServerConfig config;
  config.max_resident_bytes_per_scene = 16 << 20;
  // Room for the built-in series (its fields, as resampled and as read) and two more.
  auto builtin = load_builtin_reaction_path();
  ASSERT_TRUE(builtin.ok());
  const std::size_t charge = builtin->memory_bytes() + (16 << 20);
  config.max_scene_bytes_total = charge * 3 + charge / 2;
  TestServer server(config);
  auto stub = server.stub();
  ASSERT_TRUE(load(*stub, "a").ok());
  ASSERT_TRUE(load(*stub, "b").ok());
  StreamReader on_a;  // a is in use from now on
  on_a.open(*stub, testing::attach_private("a"));
  ASSERT_TRUE(on_a.wait_for([&] { return on_a.frames > 0; }));
  // c does not fit: b, idle, is unloaded for it; a, in use, stays.
  ASSERT_TRUE(load(*stub, "c").ok());
  EXPECT_EQ(served(*stub), (std::set<std::string>{"hcn-hnc", "a", "c"}));
  StreamReader on_c;
  on_c.open(*stub, testing::attach_private("c"));
  ASSERT_TRUE(on_c.wait_for([&] { return on_c.frames > 0; }));
  // Nothing idle is left to unload: refused, saying what it needs and what is held.
  const grpc::Status d = load(*stub, "d");
  EXPECT_EQ(d.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(d.error_message().find("MiB"), std::string::npos) << d.error_message();

  // Unloading a scene in use: the session on it goes on until it ends.
  EXPECT_TRUE(unload(*stub, "a").ok());
  const int before = on_a.frames;
  ASSERT_TRUE(on_a.stream->Write(camera_update(2, 100)));
  EXPECT_TRUE(on_a.wait_for([&] { return on_a.frames > before; }));
  EXPECT_EQ(served(*stub), (std::set<std::string>{"hcn-hnc", "c"}));
  EXPECT_EQ(unload(*stub, "hcn-hnc").error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(unload(*stub, "nope").error_code(), grpc::StatusCode::NOT_FOUND);
  on_a.close();
  on_c.close();
}

TEST(SceneMemory, AFrameThatCannotBeRenderedReachesTheClientAsAnErrorEvent) {
  server::ServerConfig config;
  config.max_resident_bytes_per_scene = 1 << 20;  // under what the built-in scene's frame needs
  TestServer server(config);
  auto stub = server.stub();
  grpc::ClientContext ctx;
  set_deadline(ctx, 20);
  auto stream = stub->Interact(&ctx);
  ASSERT_TRUE(stream->Write(testing::attach_private()));
  v1::ServerEvent e;
  bool told = false;
  while (!told && stream->Read(&e)) {
    told = e.has_error() && e.error().code() == int(grpc::StatusCode::RESOURCE_EXHAUSTED) &&
           e.error().message().find("frame failed") != std::string::npos;
  }
  EXPECT_TRUE(told);
  stream->WritesDone();
  while (stream->Read(&e)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(SceneMemory, OneClientHoldsAtMostItsQuotaOfScenes) {
  server::ServerConfig config;
  config.max_scenes_per_client = 1;
  TestServer server(config);
  auto stub = server.stub();
  ASSERT_TRUE(load(*stub, "mine").ok());
  const grpc::Status second = load(*stub, "another");
  EXPECT_EQ(second.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(second.error_message().find("UnloadScene"), std::string::npos);
  ASSERT_TRUE(unload(*stub, "mine").ok());
  EXPECT_TRUE(load(*stub, "another").ok());
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// The soak tool, briefly: churning and misbehaving clients leave nothing behind and memory comes
// back under its bound (the frame-rate judgement is the tool's figure, not a timed test here).
TEST(Soak, ABriefSoakLeavesNoSessionOrStreamBehindAndStaysInItsMemoryBound) {
  const auto run = testing::run_tool(
      "hvcast-soak", "--backend cpu --seconds 8 --window 4 --good 2 --churn 4 --min-fps-ratio 0");
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("cleanup: 0 sessions, 0 streams left"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("PASS"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace hvc
