// The streaming service end to end over real gRPC: scenes, frames that decode and show the
// molecule, sequences in order with audio that decodes, sessions (private, shared, refined,
// detached), clean-up of clients that vanish, and graceful shutdown.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <set>
#include <thread>

#include <grpcpp/generic/generic_stub.h>

#include <google/protobuf/descriptor.pb.h>
#include "core/audio/ogg_opus.h"
#include "core/audio/opus_codec.h"

#include "core/backend/backends.h"
#include "grpc/reflection/v1/reflection.grpc.pb.h"
#include "server/server_support.h"

namespace hvc {
namespace {

using testing::camera_update;
using testing::framing;
using testing::join_shared;
using testing::set_deadline;
using testing::small_image;
using testing::StreamReader;
using testing::TestServer;
namespace v1 = hvcast::v1;

v1::SceneDescription describe_builtin(v1::HvcastService::Stub& stub) {
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  v1::DescribeSceneRequest req;
  req.set_scene("hcn-hnc");
  v1::SceneDescription d;
  EXPECT_TRUE(stub.DescribeScene(&ctx, req, &d).ok());
  return d;
}

TEST(Service, ListsAndDescribesTheBuiltInScene) {
  TestServer server;
  auto stub = server.stub();
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  v1::ListScenesResponse list;
  ASSERT_TRUE(stub->ListScenes(&ctx, {}, &list).ok());
  ASSERT_EQ(list.scenes_size(), 1);
  EXPECT_EQ(list.scenes(0).name(), "hcn-hnc");
  EXPECT_TRUE(list.scenes(0).builtin());
  const v1::SceneDescription d = describe_builtin(*stub);
  EXPECT_EQ(d.atoms_size(), 3);
  EXPECT_EQ(d.frame_count(), 11);
  ASSERT_EQ(d.probes_size(), 1);
  EXPECT_NEAR(d.probes(0).length_bohr_at_start(), 2.1867, 1e-3);
  EXPECT_EQ(d.fields_size(), 2);
}

TEST(Service, DescribeSceneGivesTheRenderersColourLegend) {
  TestServer server;
  auto stub = server.stub();
  const v1::SceneDescription d = describe_builtin(*stub);
  const auto& legend = d.legend();
  EXPECT_EQ(legend.quantity(), "esp");
  EXPECT_EQ(legend.unit(), "hartree/e");
  EXPECT_DOUBLE_EQ(legend.min(), -0.05);  // the scene's transfer function
  EXPECT_DOUBLE_EQ(legend.max(), 0.05);
  ASSERT_EQ(legend.stops_size(), 9);
  const auto& negative = legend.stops(0);
  const auto& middle = legend.stops(4);
  const auto& positive = legend.stops(8);
  EXPECT_DOUBLE_EQ(negative.value(), -0.05);
  EXPECT_GT(negative.red(), 2 * negative.blue()) << "negative ESP is red";
  EXPECT_GT(positive.blue(), 2 * positive.red()) << "positive ESP is blue";
  EXPECT_NEAR(middle.red(), middle.blue(), 1e-6) << "zero is neutral";
  EXPECT_GT(middle.green(), 0.8);
}

TEST(Service, TheFramingCameraRendersAsFrameSceneDoes) {
  TestServer server;
  auto stub = server.stub();
  const v1::SceneDescription d = describe_builtin(*stub);
  ASSERT_TRUE(d.has_framing());
  auto render = [&](const v1::Camera& camera) {
    v1::FrameRequest req;
    req.set_scene("hcn-hnc");
    *req.mutable_camera() = camera;
    *req.mutable_image() = small_image(64, 48, v1::INTERACTIVE);
    grpc::ClientContext c;
    set_deadline(c, 30);
    v1::Frame f;
    EXPECT_TRUE(stub->RenderFrame(&c, req, &f).ok());
    return f.jpeg();
  };
  const std::string explicit_camera = render(d.framing());
  EXPECT_FALSE(explicit_camera.empty());
  EXPECT_EQ(explicit_camera, render(framing(0, 0)))
      << "a client orbiting from SceneDescription.framing starts where frame_scene does";
}

TEST(Service, RenderFrameReturnsAJpegThatShowsTheMolecule) {
  TestServer server;
  auto stub = server.stub();
  v1::FrameRequest req;
  req.set_scene("hcn-hnc");
  req.set_time(0.6);
  *req.mutable_camera() = framing();
  *req.mutable_image() = small_image(96, 72, v1::INTERACTIVE);
  grpc::ClientContext ctx;
  set_deadline(ctx, 30);
  v1::Frame f;
  const grpc::Status s = stub->RenderFrame(&ctx, req, &f);
  ASSERT_TRUE(s.ok()) << s.error_message();
  auto img = decode_jpeg(reinterpret_cast<const std::uint8_t*>(f.jpeg().data()), f.jpeg().size());
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->width, 96);
  EXPECT_EQ(img->height, 72);
  EXPECT_GT(testing::molecule_share(*img), 0.1);  // framed in the series' world box
  EXPECT_LT(testing::molecule_share(*img), 0.9);
  EXPECT_GT(f.timings().render_ms(), 0.0);
  EXPECT_EQ(f.quality(), v1::INTERACTIVE);
}

v1::ServerStats stats(v1::HvcastService::Stub& stub) {
  grpc::ClientContext ctx;
  v1::ServerStats s;
  EXPECT_TRUE(stub.GetStats(&ctx, {}, &s).ok());
  return s;
}

class ServiceOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(ServiceOnEachBackend);

TEST_P(ServiceOnEachBackend, FramesAreEncodedByTheBackendsOwnEncoderWhereItHasOneAndStatsSayWhich) {
  std::unique_ptr<Backend> backend = take_backend();
  const std::string described = backend->describe();
  const bool own = !backend->jpeg_encoder().empty();
  TestServer server({}, std::move(backend));
  auto stub = server.stub();
  v1::FrameRequest req;
  req.set_scene("hcn-hnc");
  req.set_time(0.4);
  *req.mutable_camera() = framing();
  *req.mutable_image() = small_image(160, 120, v1::FINAL);
  grpc::ClientContext ctx;
  set_deadline(ctx, 30);
  v1::Frame f;
  const grpc::Status s = stub->RenderFrame(&ctx, req, &f);
  ASSERT_TRUE(s.ok()) << described << ": " << s.error_message();
  auto img = decode_jpeg(reinterpret_cast<const std::uint8_t*>(f.jpeg().data()), f.jpeg().size());
  ASSERT_TRUE(img.ok()) << described;
  EXPECT_EQ(img->width, 160);
  EXPECT_GT(testing::molecule_share(*img), 0.1) << described;
  EXPECT_GT(f.timings().encode_ms(), 0.0) << described;
  EXPECT_EQ(stats(*stub).jpeg_encoder(), own ? "nvjpeg (GPU)" : "libjpeg-turbo (CPU)") << described;
}

TEST(Service, SequenceReturnsFramesInOrderWithAudioThatDecodes) {
  TestServer server;
  auto stub = server.stub();
  v1::SequenceRequest req;
  req.set_scene("hcn-hnc");
  req.set_time_from(0.0);
  req.set_time_to(1.0);
  req.set_frame_count(5);
  req.set_orbit_deg(90);
  *req.mutable_image() = small_image();
  req.set_audio_probe("nc-bond");
  req.set_audio_seconds(1.0);
  grpc::ClientContext ctx;
  set_deadline(ctx, 60);
  auto reader = stub->RenderSequence(&ctx, req);
  v1::SequenceItem item;
  std::vector<double> times;
  std::uint64_t expected = 1;
  OggOpusWriter ogg(1, 312, 48000);
  int pre_skip = -1;
  std::vector<std::vector<std::uint8_t>> packets;
  std::vector<double> pitches;
  while (reader->Read(&item)) {
    if (item.has_frame()) {
      EXPECT_EQ(item.frame().sequence(), expected++);
      times.push_back(item.frame().scene_time());
      auto img = decode_jpeg(reinterpret_cast<const std::uint8_t*>(item.frame().jpeg().data()),
                             item.frame().jpeg().size());
      ASSERT_TRUE(img.ok());
    } else {
      pre_skip = item.audio().pre_skip();
      packets.emplace_back(item.audio().opus().begin(), item.audio().opus().end());
      pitches.push_back(item.audio().pitch_hz());
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(times.size(), 5u);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]);
  EXPECT_DOUBLE_EQ(times.back(), 1.0);
  ASSERT_GT(pre_skip, 0);
  OggOpusWriter file(1, pre_skip, 48000);
  for (const auto& p : packets) ASSERT_TRUE(file.add_packet(p.data(), p.size(), 960).ok());
  ASSERT_TRUE(file.finish(48000).ok());
  auto pcm = decode_ogg_opus(file.bytes());
  ASSERT_TRUE(pcm.ok()) << pcm.status().to_string();
  EXPECT_EQ(pcm->size(), 48000u);
  EXPECT_GT(pitches.front(), pitches.back());  // N-C lengthens from HCN to HNC
}

TEST(Service, PrivateSessionStreamsFramesAndAudioAndRefinesWhenTheCameraStops) {
  TestServer server;
  auto stub = server.stub();
  StreamReader r;
  r.open(*stub, testing::attach_private("hcn-hnc", true));
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(r.stream->Write(camera_update(2 + i, 20 + 10 * i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(r.wait_for([&] { return r.finals > 0 && r.audio > 5; }));
  r.close();
  EXPECT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_GE(r.frames, 2);
  ASSERT_FALSE(r.roles.empty());
  EXPECT_EQ(r.roles.front(), "private");
}

TEST(Service, SharedSessionDeliversTheSameFramesToSeveralViewersAndOnlyThePresenterDrives) {
  TestServer server;
  auto stub = server.stub();
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  *create.mutable_image() = small_image();
  v1::SessionTokens tokens;
  ASSERT_TRUE(stub->CreateSession(&ctx, create, &tokens).ok());
  auto join = [&](const std::string& token) { return join_shared(tokens, token); };
  StreamReader presenter, a, b;
  presenter.open(*stub, join(tokens.presenter_token()));
  a.open(*stub, join(tokens.viewer_token()));
  b.open(*stub, join(tokens.viewer_token()));
  ASSERT_TRUE(a.wait_for([&] { return a.frames > 0 && b.frames > 0; }));
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(presenter.stream->Write(camera_update(2 + i, 60 + 30 * i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
  }
  // A viewer's update is ignored with a notice, not obeyed.
  ASSERT_TRUE(a.stream->Write(camera_update(2, 300)));
  ASSERT_TRUE(a.wait_for([&] { return a.finals > 0 && b.finals > 0; }));
  presenter.close();
  a.close();
  b.close();
  std::size_t common = 0;
  for (const auto& j : a.jpegs) common += b.jpegs.count(j) && presenter.jpegs.count(j) ? 1 : 0;
  EXPECT_GE(common, 2u);  // the same encoded frames, byte for byte, for all three
  EXPECT_EQ(presenter.roles.front(), "presenter");
  EXPECT_EQ(a.roles.front(), "viewer");
  EXPECT_GE(std::count(a.roles.begin(), a.roles.end(), "viewer"), 2);  // joined + ignored
}

TEST(Service, AStalledViewerDoesNotSlowAnotherAndHasItsFramesSkipped) {
  TestServer server;
  auto stub = server.stub();
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  *create.mutable_image() = small_image(160, 120);
  create.mutable_image()->set_jpeg_quality(100);
  create.mutable_image()->set_chroma(v1::CHROMA_444);
  v1::SessionTokens tokens;
  ASSERT_TRUE(stub->CreateSession(&ctx, create, &tokens).ok());
  auto join = [&](const std::string& token) { return join_shared(tokens, token); };
  // The stalled viewer's channel has a small flow-control window, so the server's writes to it
  // block as soon as it stops reading, as on a slow network.
  grpc::ChannelArguments small_window;
  small_window.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  small_window.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 16 * 1024);
  auto slow_stub = server.stub(small_window);
  StreamReader presenter, slow, fast;
  presenter.open(*stub, join(tokens.presenter_token()));
  fast.open(*stub, join(tokens.viewer_token()));
  slow.open(*slow_stub, join(tokens.viewer_token()));
  ASSERT_TRUE(fast.wait_for([&] { return fast.frames > 0 && slow.frames > 0; }));
  slow.paused = true;
  v1::ClientUpdate play;
  play.set_client_sequence(2);
  play.mutable_play()->set_rate(0.25);
  play.mutable_play()->set_loop(true);
  ASSERT_TRUE(presenter.stream->Write(play));
  const int fast_before = fast.frames, presenter_before = presenter.frames;
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const int fast_during = fast.frames - fast_before;
  const int presenter_during = presenter.frames - presenter_before;
  // Measured against the presenter in the same window, not a frame rate: how fast a time
  // change renders depends on the machine and its load, the fan-out's fairness does not.
  EXPECT_GE(presenter_during, 3) << "the session did not play";
  EXPECT_GE(fast_during, presenter_during - 1) << "the fast viewer was held up by the stalled one";
  slow.paused = false;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  presenter.close();
  fast.close();
  slow.close();
  EXPECT_LT(slow.frames, fast.frames);
  EXPECT_GT(slow.last_skipped, 0u);
}

TEST(Service, AViewerMayDetachToItsOwnCamera) {
  TestServer server;
  auto stub = server.stub();
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  *create.mutable_image() = small_image();
  v1::SessionTokens tokens;
  ASSERT_TRUE(stub->CreateSession(&ctx, create, &tokens).ok());
  v1::ClientUpdate u;
  u.mutable_attach()->set_session_id(tokens.session_id());
  u.mutable_attach()->set_token(tokens.viewer_token());
  StreamReader viewer;
  viewer.open(*stub, u);
  ASSERT_TRUE(viewer.wait_for([&] { return viewer.frames > 0; }));
  v1::ClientUpdate detach;
  detach.set_client_sequence(2);
  detach.set_detach(true);
  ASSERT_TRUE(viewer.stream->Write(detach));
  ASSERT_TRUE(viewer.stream->Write(camera_update(3, 140)));
  const int before = viewer.frames;
  ASSERT_TRUE(viewer.wait_for([&] { return viewer.frames > before; }));
  viewer.close();
  EXPECT_TRUE(viewer.status.ok()) << viewer.status.error_message();
  EXPECT_NE(std::find(viewer.roles.begin(), viewer.roles.end(), "detached"), viewer.roles.end());
}

TEST(Service, AClientThatVanishesIsCleanedUp) {
  TestServer server;
  auto stub = server.stub();
  {
    StreamReader r;
    r.open(*stub, testing::attach_private());
    ASSERT_TRUE(r.wait_for([&] { return r.frames > 0; }));
    EXPECT_EQ(stats(*stub).sessions(), 1);
    r.ctx->TryCancel();  // the client disappears without closing its stream
    r.thread.join();
    r.status = r.stream->Finish();
  }
  bool clean = false;
  for (int i = 0; i < 200 && !clean; ++i) {
    const auto s = stats(*stub);
    clean = s.sessions() == 0 && s.clients() == 0;
    if (!clean) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(clean);
}

TEST(Service, ShutdownEndsOpenStreamsWithUnavailable) {
  auto server = std::make_unique<TestServer>();
  auto stub = server->stub();
  StreamReader r;
  r.open(*stub, testing::attach_private());
  ASSERT_TRUE(r.wait_for([&] { return r.frames > 0; }));
  server->server().shutdown(1000);
  r.thread.join();
  r.status = r.stream->Finish();
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNAVAILABLE) << r.status.error_message();
}

// grpc.health.v1.Health/Check for one service name, spoken as raw protobuf
// (HealthCheckRequest{service: name}); returns the call's status and the reply's bytes.
std::pair<grpc::Status, std::string> health_check(TestServer& server, const std::string& service) {
  grpc::GenericStub generic(server.channel());
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  std::string request_bytes;
  if (!service.empty()) {
    request_bytes = std::string("\x0a", 1) + char(service.size()) + service;
  }
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request(&slice, 1), response;
  std::promise<grpc::Status> done;
  generic.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                    [&](grpc::Status s) { done.set_value(s); });
  const grpc::Status s = done.get_future().get();
  std::string bytes;
  std::vector<grpc::Slice> slices;
  if (s.ok() && response.Dump(&slices).ok()) {
    for (const auto& sl : slices)
      bytes.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  }
  return {s, bytes};
}

TEST(Service, HealthCheckingAnswersServingForTheServerAndForTheServiceByName) {
  TestServer server;
  for (const std::string name : {"", "hvcast.v1.HvcastService"}) {
    const auto [status, bytes] = health_check(server, name);
    ASSERT_TRUE(status.ok()) << "'" << name << "': " << status.error_message();
    EXPECT_EQ(bytes, std::string("\x08\x01", 2)) << name;  // status: SERVING
  }
  EXPECT_EQ(health_check(server, "no.such.Service").first.error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// Server reflection (grpcurl's way in), spoken as raw protobuf over a generic stream so the test
// needs no copy of reflection.proto: ServerReflectionRequest{list_services: ""} is field 7, an
// empty string; the answer lists the services by full name.
TEST(Service, ReflectionV1ListsTheServicesAndDescribesThemFromTheirFiles) {
  TestServer server;
  auto stub = grpc::reflection::v1::ServerReflection::NewStub(server.channel());
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  auto stream = stub->ServerReflectionInfo(&ctx);
  grpc::reflection::v1::ServerReflectionRequest list, symbol, missing;
  list.set_list_services("");
  symbol.set_file_containing_symbol("hvcast.v1.HvcastService");
  missing.set_file_containing_symbol("no.such.Thing");
  grpc::reflection::v1::ServerReflectionResponse r;
  ASSERT_TRUE(stream->Write(list) && stream->Read(&r));
  std::set<std::string> names;
  for (const auto& service : r.list_services_response().service()) names.insert(service.name());
  EXPECT_TRUE(names.count("hvcast.v1.HvcastService") && names.count("grpc.health.v1.Health") &&
              names.count("grpc.reflection.v1.ServerReflection"));
  ASSERT_TRUE(stream->Write(symbol) && stream->Read(&r));
  std::set<std::string> files;
  for (const auto& bytes : r.file_descriptor_response().file_descriptor_proto()) {
    google::protobuf::FileDescriptorProto file;
    ASSERT_TRUE(file.ParseFromString(bytes));
    files.insert(file.name());
  }
  EXPECT_TRUE(files.count("hvcast/v1/service.proto") && files.count("hvcast/v1/scene.proto"));
  ASSERT_TRUE(stream->Write(missing) && stream->Read(&r));
  EXPECT_EQ(r.error_response().error_code(), static_cast<int>(grpc::StatusCode::NOT_FOUND));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(Service, ReflectionListsTheServiceAndHealth) {
  TestServer server;
  grpc::GenericStub generic(server.channel());
  grpc::ClientContext ctx;
  set_deadline(ctx, 10);
  grpc::CompletionQueue cq;
  auto call = generic.PrepareCall(
      &ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  auto step = [&](void* tag) {
    void* got = nullptr;
    bool ok = false;
    return cq.Next(&got, &ok) && ok && got == tag;
  };
  int tags[5];
  call->StartCall(&tags[0]);
  ASSERT_TRUE(step(&tags[0]));
  const std::string list_services("\x3a\x00", 2);
  grpc::Slice slice(list_services);
  grpc::ByteBuffer request(&slice, 1), response;
  call->Write(request, &tags[1]);
  ASSERT_TRUE(step(&tags[1]));
  call->Read(&response, &tags[2]);
  ASSERT_TRUE(step(&tags[2]));
  call->WritesDone(&tags[3]);
  ASSERT_TRUE(step(&tags[3]));
  grpc::Status status;
  call->Finish(&status, &tags[4]);
  ASSERT_TRUE(step(&tags[4]));
  EXPECT_TRUE(status.ok()) << status.error_message();
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& sl : slices) bytes.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  EXPECT_NE(bytes.find("hvcast.v1.HvcastService"), std::string::npos);
  EXPECT_NE(bytes.find("grpc.health.v1.Health"), std::string::npos);
  cq.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (cq.Next(&tag, &ok)) {
  }
}

}  // namespace
}  // namespace hvc
