// Every bad field gets INVALID_ARGUMENT or NOT_FOUND (or the limit's code) with a message naming
// it, over real gRPC, and the server keeps serving other clients afterwards.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>

#include "core/data/builtin.h"
#include "server/server_support.h"
#include "test_support.h"

namespace hvc {
namespace {

using testing::framing;
using testing::small_image;
using testing::TestServer;
namespace v1 = hvcast::v1;

v1::FrameRequest good_frame() {
  v1::FrameRequest r;
  r.set_scene("hcn-hnc");
  r.set_time(0.2);
  *r.mutable_camera() = framing();
  *r.mutable_image() = small_image(32, 24);
  return r;
}

grpc::Status render(v1::HvcastService::Stub& stub, const v1::FrameRequest& r) {
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 30);
  v1::Frame f;
  return stub.RenderFrame(&ctx, r, &f);
}

TEST(BadInput, EveryBadFrameFieldGetsItsCodeAndNamesTheField) {
  TestServer server;
  auto stub = server.stub();
  struct Case {
    const char* what;
    std::function<void(v1::FrameRequest&)> edit;
    grpc::StatusCode code;
    const char* mentions;
  };
  const Case cases[] = {
      {"unknown scene", [](auto& r) { r.set_scene("nope"); }, grpc::StatusCode::NOT_FOUND, "nope"},
      {"time above range", [](auto& r) { r.set_time(1.5); }, grpc::StatusCode::INVALID_ARGUMENT,
       "time"},
      {"NaN time", [](auto& r) { r.set_time(std::nan("")); }, grpc::StatusCode::INVALID_ARGUMENT,
       "time"},
      {"NaN camera",
       [](auto& r) {
         r.mutable_camera()->set_frame_scene(false);
         r.mutable_camera()->mutable_eye()->set_x(std::nan(""));
         r.mutable_camera()->mutable_target()->set_x(0);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "camera"},
      {"camera without eye", [](auto& r) { r.mutable_camera()->set_frame_scene(false); },
       grpc::StatusCode::INVALID_ARGUMENT, "camera"},
      {"up parallel to view",
       [](auto& r) {
         auto* c = r.mutable_camera();
         c->set_frame_scene(false);
         c->mutable_eye()->set_z(10);
         c->mutable_target()->set_z(0);
         c->mutable_up()->set_z(1);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "parallel"},
      {"zero fov", [](auto& r) { r.mutable_camera()->set_fov_deg(-3); },
       grpc::StatusCode::INVALID_ARGUMENT, "fov"},
      {"zero width",
       [](auto& r) {
         r.mutable_image()->set_width(0);
         r.mutable_image()->set_height(10);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "image.width"},
      {"huge image",
       [](auto& r) {
         r.mutable_image()->set_width(8000);
         r.mutable_image()->set_height(8000);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "image.width"},
      {"jpeg quality", [](auto& r) { r.mutable_image()->set_jpeg_quality(101); },
       grpc::StatusCode::INVALID_ARGUMENT, "jpeg_quality"},
      {"unknown quality", [](auto& r) { r.mutable_image()->set_quality(v1::Quality(42)); },
       grpc::StatusCode::INVALID_ARGUMENT, "quality"},
  };
  for (const Case& c : cases) {
    v1::FrameRequest r = good_frame();
    c.edit(r);
    const grpc::Status s = render(*stub, r);
    EXPECT_EQ(s.error_code(), c.code) << c.what << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(c.mentions), std::string::npos)
        << c.what << ": " << s.error_message();
  }
  // The server is unharmed: a good request still renders.
  EXPECT_TRUE(render(*stub, good_frame()).ok());
}

grpc::Status sequence(v1::HvcastService::Stub& stub, const v1::SequenceRequest& r) {
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 30);
  auto reader = stub.RenderSequence(&ctx, r);
  v1::SequenceItem item;
  while (reader->Read(&item)) {
  }
  return reader->Finish();
}

TEST(BadInput, BadSequenceFieldsAndUnknownProbesAreRefused) {
  TestServer server;
  auto stub = server.stub();
  v1::SequenceRequest r;
  r.set_scene("hcn-hnc");
  r.set_frame_count(2);
  *r.mutable_image() = small_image(16, 12);
  auto with = [&](auto edit) {
    v1::SequenceRequest x = r;
    edit(x);
    return sequence(*stub, x);
  };
  auto s = with([](auto& x) { x.set_frame_count(0); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("frame_count"), std::string::npos);
  s = with([](auto& x) { x.set_time_to(7); });
  EXPECT_NE(s.error_message().find("time_to"), std::string::npos);
  s = with([](auto& x) {
    x.set_audio_probe("no-such-probe");
    x.set_audio_seconds(1);
  });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("no-such-probe"), std::string::npos);
  s = with([](auto& x) { x.set_audio_probe("nc-bond"); });
  EXPECT_NE(s.error_message().find("audio_seconds"), std::string::npos);
  EXPECT_TRUE(sequence(*stub, r).ok());
}

// What one Interact stream ended with, and the update errors it was sent on the way.
struct InteractOutcome {
  grpc::Status status;
  std::vector<v1::UpdateError> errors;
  int frames = 0;
};

InteractOutcome interact(v1::HvcastService::Stub& stub, const std::vector<v1::ClientUpdate>& us) {
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 20);
  auto stream = stub.Interact(&ctx);
  for (const auto& u : us) stream->Write(u);
  stream->WritesDone();
  InteractOutcome out;
  v1::ServerEvent e;
  while (stream->Read(&e)) {
    if (e.has_error()) out.errors.push_back(e.error());
    out.frames += e.has_frame();
  }
  out.status = stream->Finish();
  return out;
}

grpc::Status interact_once(v1::HvcastService::Stub& stub, const std::vector<v1::ClientUpdate>& us) {
  return interact(stub, us).status;
}

// One bad update after a good attach: an error event with the code and the field; the stream
// goes on and ends cleanly.
void expect_update_error(v1::HvcastService::Stub& stub, v1::ClientUpdate bad, grpc::StatusCode code,
                         const std::string& mentions) {
  bad.set_client_sequence(7);
  v1::ClientUpdate good;
  good.set_client_sequence(8);
  *good.mutable_camera() = framing(70, 10);
  const InteractOutcome r = interact(stub, {testing::attach_private(), bad, good});
  EXPECT_TRUE(r.status.ok()) << mentions << ": " << r.status.error_message();
  ASSERT_EQ(r.errors.size(), 1u) << mentions;
  EXPECT_EQ(r.errors[0].code(), static_cast<int>(code)) << r.errors[0].message();
  EXPECT_EQ(r.errors[0].client_sequence(), 7u);
  EXPECT_NE(r.errors[0].message().find(mentions), std::string::npos) << r.errors[0].message();
}

TEST(BadInput, InteractRefusesBadAttachAndUpdatesWithTheirCodes) {
  TestServer server;
  auto stub = server.stub();
  v1::ClientUpdate camera;
  *camera.mutable_camera() = framing();
  auto s = interact_once(*stub, {camera});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("attach"), std::string::npos);
  v1::ClientUpdate bad_scene = testing::attach_private("nope");
  s = interact_once(*stub, {bad_scene});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  v1::ClientUpdate join;
  join.mutable_attach()->set_session_id("no-such-session");
  s = interact_once(*stub, {join});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("session_id"), std::string::npos);
}

TEST(BadInput, ABadUpdateAfterAttachGetsAnErrorEventAndTheStreamGoesOn) {
  TestServer server;
  auto stub = server.stub();
  v1::ClientUpdate bad_time;
  bad_time.set_time(-1);
  expect_update_error(*stub, bad_time, grpc::StatusCode::INVALID_ARGUMENT, "time");
  v1::ClientUpdate bad_probe;
  bad_probe.set_probe("ray:0,0,40:0,0,1");  // misses every atom
  expect_update_error(*stub, bad_probe, grpc::StatusCode::FAILED_PRECONDITION, "hits no atom");
  v1::ClientUpdate play;
  play.mutable_play()->set_rate(100);
  expect_update_error(*stub, play, grpc::StatusCode::INVALID_ARGUMENT, "play.rate");
  v1::ClientUpdate nan_camera;
  nan_camera.mutable_camera()->mutable_eye()->set_x(std::nan(""));
  nan_camera.mutable_camera()->mutable_target()->set_x(0);
  expect_update_error(*stub, nan_camera, grpc::StatusCode::INVALID_ARGUMENT, "camera");
  v1::ClientUpdate unknown_probe;
  unknown_probe.set_probe("no-such-probe");
  expect_update_error(*stub, unknown_probe, grpc::StatusCode::NOT_FOUND, "no-such-probe");
  v1::ClientUpdate again = testing::attach_private();
  expect_update_error(*stub, again, grpc::StatusCode::INVALID_ARGUMENT, "attached already");
}

// One raw message on a streaming method, then the call's status.
grpc::Status raw_stream_call(TestServer& server, const std::string& method,
                             const std::string& message) {
  grpc::GenericStub generic(server.channel());
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 20);
  grpc::CompletionQueue cq;
  auto call = generic.PrepareCall(&ctx, "/hvcast.v1.HvcastService/" + method, &cq);
  void* tag = nullptr;
  bool ok = false;
  call->StartCall(reinterpret_cast<void*>(1));
  EXPECT_TRUE(cq.Next(&tag, &ok) && ok);
  grpc::Slice slice(message);
  grpc::ByteBuffer bytes(&slice, 1);
  call->Write(bytes, reinterpret_cast<void*>(2));
  EXPECT_TRUE(cq.Next(&tag, &ok));
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(3));
  while (cq.Next(&tag, &ok) && tag != reinterpret_cast<void*>(3)) {
  }
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  return status;
}

const std::string kGarbage = "\xff\xff\xff\xff\x0f not a protobuf";

TEST(BadInput, MalformedBytesOnInteractEndItWithInvalidArgumentNotACleanEnd) {
  TestServer server;
  const grpc::Status status = raw_stream_call(server, "Interact", kGarbage);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_NE(status.error_message().find("not a hvcast.v1.ClientUpdate"), std::string::npos);
}

// Bytes that are no request of the call's type, on every unary call: INVALID_ARGUMENT.
TEST(BadInput, MalformedBytesOnAUnaryCallAnswerInvalidArgument) {
  TestServer server;
  grpc::GenericStub generic(server.channel());
  for (const char* method : {"RenderFrame", "CreateSession", "LoadScene", "DescribeScene"}) {
    grpc::ClientContext ctx;
    testing::set_deadline(ctx, 20);
    grpc::Slice slice(kGarbage);
    grpc::ByteBuffer request(&slice, 1), response;
    std::promise<grpc::Status> done;
    generic.UnaryCall(&ctx, std::string("/hvcast.v1.HvcastService/") + method, grpc::StubOptions(),
                      &request, &response, [&](grpc::Status s) { done.set_value(s); });
    const grpc::Status s = done.get_future().get();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << method << ": " << s.error_code() << " " << s.error_message();
    EXPECT_NE(s.error_message().find("not a hvcast.v1."), std::string::npos) << s.error_message();
  }
  const grpc::Status sequence = raw_stream_call(server, "RenderSequence", kGarbage);
  EXPECT_EQ(sequence.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << sequence.error_message();
  EXPECT_NE(sequence.error_message().find("hvcast.v1.SequenceRequest"), std::string::npos);
}

TEST(BadInput, SharedSessionTokensAreChecked) {
  TestServer server;
  auto stub = server.stub();
  grpc::ClientContext ctx;
  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  *create.mutable_image() = small_image();
  v1::SessionTokens tokens;
  ASSERT_TRUE(stub->CreateSession(&ctx, create, &tokens).ok());
  v1::ClientUpdate join;
  join.mutable_attach()->set_session_id(tokens.session_id());
  join.mutable_attach()->set_token("guess");
  const auto s = interact_once(*stub, {join});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
}

TEST(BadInput, LimitsAnswerWithResourceExhausted) {
  server::ServerConfig config;
  config.max_sessions = 1;
  config.max_updates_per_second = 20;
  TestServer server(config);
  auto stub = server.stub();
  // One session open; a second is refused.
  grpc::ClientContext ctx;
  auto first = stub->Interact(&ctx);
  ASSERT_TRUE(first->Write(testing::attach_private()));
  v1::ServerEvent e;
  ASSERT_TRUE(first->Read(&e));
  auto s = interact_once(*stub, {testing::attach_private()});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.error_message().find("sessions"), std::string::npos);
  // Updates beyond the rate are dropped with an error event (one a second at most); the stream
  // that floods goes on.
  v1::ClientUpdate u;
  *u.mutable_camera() = framing();
  for (int i = 0; i < 200; ++i) {
    u.set_client_sequence(2 + i);
    if (!first->Write(u)) break;
  }
  first->WritesDone();
  std::vector<v1::UpdateError> errors;
  while (first->Read(&e)) {
    if (e.has_error()) errors.push_back(e.error());
  }
  s = first->Finish();
  EXPECT_TRUE(s.ok()) << s.error_message();
  ASSERT_GE(errors.size(), 1u);
  EXPECT_LE(errors.size(), 2u);  // one a second
  EXPECT_EQ(errors[0].code(), static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED));
  EXPECT_NE(errors[0].message().find("updates per second"), std::string::npos);
}

TEST(BadInput, ApiTokenIsRequiredWhenConfigured) {
  server::ServerConfig config;
  config.api_token = "s3cret";
  TestServer server(config);
  auto stub = server.stub();
  grpc::ClientContext bare;
  v1::ListScenesResponse list;
  EXPECT_EQ(stub->ListScenes(&bare, {}, &list).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  grpc::ClientContext with;
  with.AddMetadata("authorization", "Bearer s3cret");
  EXPECT_TRUE(stub->ListScenes(&with, {}, &list).ok());
}

TEST(BadInput, SceneFilesStayInsideTheSceneFolder) {
  testing::TempDir dir;
  std::ifstream builtin(builtin_data_dir() + "/scenes/hcn-hnc.json");
  std::stringstream text;
  text << builtin.rdbuf();
  std::string json = text.str();
  const auto name_at = json.find("\"hcn-hnc\"");
  json.replace(name_at, 9, "\"mine\"");
  dir.write("mine.json", json);
  server::ServerConfig config;
  config.scenes_dir = dir.file("");
  TestServer server(config);
  auto stub = server.stub();
  auto load = [&](v1::LoadSceneRequest r) {
    grpc::ClientContext ctx;
    testing::set_deadline(ctx, 30);
    v1::SceneDescription d;
    return stub->LoadScene(&ctx, r, &d);
  };
  v1::ListScenesResponse list;
  grpc::ClientContext ctx;
  ASSERT_TRUE(stub->ListScenes(&ctx, {}, &list).ok());
  EXPECT_EQ(list.scenes_size(), 2);  // built in + mine.json from the folder
  v1::LoadSceneRequest r;
  r.set_file("../etc/passwd");
  EXPECT_EQ(load(r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r.set_file("/etc/passwd");
  EXPECT_EQ(load(r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r.set_file("missing.json");
  EXPECT_EQ(load(r).error_code(), grpc::StatusCode::NOT_FOUND);
  r.set_file("mine.json");
  EXPECT_EQ(load(r).error_code(), grpc::StatusCode::FAILED_PRECONDITION);  // loaded already
  r.set_replace(true);
  EXPECT_TRUE(load(r).ok());
  v1::LoadSceneRequest bytes;
  std::string other = json;
  other.replace(other.find("\"mine\""), 6, "\"sent\"");
  bytes.set_json(other);
  EXPECT_TRUE(load(bytes).ok());
  bytes.set_json("{\"name\": \"x\", \"series\": \"../../data\"}");
  auto s = load(bytes);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find(".."), std::string::npos);
  bytes.set_json(std::string(2 << 20, ' '));
  EXPECT_EQ(load(bytes).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  bytes.set_json("{\"name\": \"broken\",\n \"series\": builtin}");
  s = load(bytes);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("scene JSON: "), std::string::npos) << s.error_message();
  EXPECT_NE(s.error_message().find("at line 2, column 12"), std::string::npos) << s.error_message();
  grpc::ClientContext after;
  EXPECT_TRUE(stub->ListScenes(&after, {}, &list).ok());  // still serving
}

}  // namespace
}  // namespace hvc
