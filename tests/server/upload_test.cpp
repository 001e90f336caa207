// Uploads and scenes made from them, over real gRPC: psi4 frames from a folder outside the
// server's scene folder become a scene that renders and whose probe's pitch moves along the
// path; resumes, repeats, limits, expiry and identities; bad files refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "client/uploader.h"
#include "core/image/image_io.h"
#include "server/server_support.h"
#include "test_support.h"

namespace hvc {
namespace {

namespace v1 = hvcast::v1;
using testing::TestServer;

std::vector<std::string> water_paths(bool with_xyz = true) {
  std::vector<std::string> out;
  const std::string dir = testing::test_data("uploads/psi4-water/");
  for (const char* name : {"a-far", "b-late", "c-early", "w-start"}) {
    out.push_back(dir + name + ".density.cube.gz");
    out.push_back(dir + name + ".esp.cube.gz");
  }
  if (with_xyz) out.push_back(dir + "path.xyz");
  return out;
}

struct Uploader {
  explicit Uploader(TestServer& server, std::string browser = "") {
    channel.channel = server.channel();
    stub = v1::HvcastService::NewStub(channel.channel);
    if (!browser.empty()) options.metadata.emplace_back("hvcast-on-behalf-of", browser);
  }
  StatusOr<client::UploadProgress> upload(const std::vector<client::LocalFile>& files) {
    return client::upload_files(*stub, channel, files, options);
  }
  StatusOr<v1::MadeScene> make(const std::string& name, const std::vector<client::LocalFile>& f) {
    return client::make_scene(*stub, channel, name, f, false, options);
  }
  v1::CheckUploadsResponse check(const std::vector<client::LocalFile>& files) {
    grpc::ClientContext ctx;
    for (const auto& [k, v] : options.metadata) ctx.AddMetadata(k, v);
    v1::CheckUploadsRequest request;
    for (const auto& f : files) request.add_sha256(f.sha256);
    v1::CheckUploadsResponse response;
    const grpc::Status s = stub->CheckUploads(&ctx, request, &response);
    EXPECT_TRUE(s.ok()) << s.error_message();
    // One entry per digest asked, so that a test may index it even when the call failed.
    while (response.files_size() < request.sha256_size()) response.add_files();
    return response;
  }
  client::OpenChannel channel;
  std::unique_ptr<v1::HvcastService::Stub> stub;
  client::UploadOptions options;
};

std::vector<client::LocalFile> read_files(const std::vector<std::string>& paths) {
  auto files = client::read_local_files(paths);
  EXPECT_TRUE(files.ok()) << files.status().to_string();
  return files.ok() ? *files : std::vector<client::LocalFile>{};
}

bool has_guess(const v1::MadeScene& made, const std::string& text) {
  for (const auto& g : made.guesses()) {
    if (g.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(Uploads, Psi4FramesFromAnotherFolderBecomeASceneThatRendersAndSounds) {
  TestServer server;
  Uploader up(server);
  const auto files = read_files(water_paths());
  auto sent = up.upload(files);
  ASSERT_TRUE(sent.ok()) << sent.status().to_string();
  EXPECT_GT(sent->sent, 100000u);
  EXPECT_EQ(sent->skipped, 0u);
  auto made = up.make("water", files);
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  const auto& d = made->description();
  EXPECT_EQ(d.frame_count(), 4);
  ASSERT_EQ(d.probes_size(), 1);
  EXPECT_EQ(d.probes(0).id(), "bond-0-1") << "the stretched O-H: two O-H bonds, so by index";
  EXPECT_TRUE(has_guess(*made, "whose length changes most"));
  EXPECT_TRUE(has_guess(*made, "isovalue 0.001"));
  EXPECT_TRUE(has_guess(*made, "colour range"));
  EXPECT_TRUE(has_guess(*made, "the order of the geometries in path.xyz"));
  EXPECT_NE(made->scene_json().find("\"series_manifest\""), std::string::npos);
  EXPECT_NE(made->scene_json().find("sha256:"), std::string::npos);

  // It renders.
  grpc::ClientContext ctx;
  v1::FrameRequest frame;
  frame.set_scene("water");
  frame.set_time(0.5);
  frame.mutable_camera()->set_frame_scene(true);
  frame.mutable_image()->set_width(96);
  frame.mutable_image()->set_height(72);
  frame.mutable_image()->set_quality(v1::DRAFT);
  v1::Frame out;
  ASSERT_TRUE(up.stub->RenderFrame(&ctx, frame, &out).ok());
  auto image =
      decode_jpeg(reinterpret_cast<const std::uint8_t*>(out.jpeg().data()), out.jpeg().size());
  ASSERT_TRUE(image.ok());
  int lit = 0;
  for (std::size_t i = 0; i < image->pixels.size(); ++i) lit += image->pixels[i] > 40;
  EXPECT_GT(lit, 500) << "the framed molecule covers part of the image";

  // The probe's pitch moves along the path: the bond lengthens, the pitch falls.
  grpc::ClientContext seq_ctx;
  v1::SequenceRequest seq;
  seq.set_scene("water");
  seq.set_frame_count(2);
  seq.mutable_camera()->set_frame_scene(true);
  seq.set_time_from(0);
  seq.set_time_to(1);
  *seq.mutable_image() = frame.image();
  seq.set_audio_probe(d.probes(0).id());
  seq.set_audio_seconds(1.0);
  auto reader = up.stub->RenderSequence(&seq_ctx, seq);
  v1::SequenceItem item;
  double first = 0, last = 0;
  while (reader->Read(&item)) {
    if (!item.has_audio() || item.audio().pitch_hz() <= 0) continue;
    if (first == 0) first = item.audio().pitch_hz();
    last = item.audio().pitch_hz();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GT(first, last * 1.2) << "pitch " << first << " Hz at the start, " << last
                               << " at the end";
}

TEST(Uploads, ASecondUploadSendsNoBytesAndACutOneResumesWhereItStopped) {
  TestServer server;
  Uploader up(server);
  const auto files = read_files(water_paths(false));
  std::uint64_t total = 0;
  for (const auto& f : files) total += f.bytes.size();
  // A connection cut halfway through the first file: its first half is sent, arrives, and the
  // stream ends without the rest.
  ASSERT_FALSE(files.empty());
  const client::LocalFile& first = files[0];
  const std::uint64_t half = first.bytes.size() / 2;
  {
    grpc::ClientContext ctx;
    v1::UploadResult result;
    auto writer = up.stub->Upload(&ctx, &result);
    for (std::uint64_t at = 0; at < half; at += 4096) {
      v1::UploadChunk chunk;
      chunk.set_sha256(first.sha256);
      chunk.set_size(static_cast<std::int64_t>(first.bytes.size()));
      chunk.set_offset(static_cast<std::int64_t>(at));
      chunk.set_data(first.bytes.substr(at, std::min<std::uint64_t>(4096, half - at)));
      chunk.set_name(first.name);
      ASSERT_TRUE(writer->Write(chunk));
    }
    for (int i = 0; i < 200 && up.check({first}).files(0).received() < std::int64_t(half); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ctx.TryCancel();
    (void)writer->Finish();
  }
  auto held = up.check(files);
  EXPECT_EQ(held.files(0).received(), std::int64_t(half)) << "what arrived before the cut stays";
  EXPECT_FALSE(held.files(0).complete());
  auto rest = up.upload(files);
  ASSERT_TRUE(rest.ok()) << rest.status().to_string();
  EXPECT_EQ(rest->skipped, half);
  EXPECT_EQ(rest->sent, total - half);
  auto again = up.upload(files);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->sent, 0u) << "every digest is held already";
  EXPECT_EQ(again->skipped, total);
  const auto all = up.check(files);
  for (const auto& h : all.files()) EXPECT_TRUE(h.complete()) << h.name();
}

TEST(Uploads, BytesThatDoNotMatchTheirDigestAreDroppedAndNamed) {
  TestServer server;
  Uploader up(server);
  auto files = read_files({water_paths()[0]});
  files[0].sha256 = client::sha256_hex("something else");
  auto sent = up.upload(files);
  ASSERT_FALSE(sent.ok());
  EXPECT_NE(sent.status().message().find("a-far.density.cube.gz"), std::string::npos)
      << sent.status().message();
  EXPECT_NE(sent.status().message().find("SHA-256"), std::string::npos);
  EXPECT_FALSE(up.check(files).files(0).complete());
  EXPECT_EQ(up.check(files).files(0).received(), 0);
  auto made = up.make("broken", files);
  EXPECT_FALSE(made.ok());
  EXPECT_EQ(made.status().code(), StatusCode::kNotFound);
}

TEST(Uploads, TwoIdentitiesCannotSeeOrUseEachOthersFiles) {
  TestServer server;
  Uploader alice(server, "192.0.2.10"), bob(server, "192.0.2.20");
  const auto files = read_files(water_paths());
  ASSERT_TRUE(alice.upload(files).ok());
  const auto bobs = bob.check(files);
  for (const auto& h : bobs.files()) EXPECT_FALSE(h.complete());
  auto stolen = bob.make("bobs", files);
  ASSERT_FALSE(stolen.ok());
  EXPECT_EQ(stolen.status().code(), StatusCode::kNotFound) << stolen.status().to_string();
  // Bob sends the same bytes himself: stored once, now his too.
  auto own = bob.upload(files);
  ASSERT_TRUE(own.ok());
  EXPECT_GT(own->sent, 0u);
  EXPECT_TRUE(bob.make("bobs", files).ok());
}

TEST(Uploads, UploadsDoNotSurviveARestartAndTheServerSaysSo) {
  const auto files = read_files({water_paths()[0]});
  {
    TestServer server;
    Uploader up(server);
    ASSERT_TRUE(up.upload(files).ok());
    EXPECT_TRUE(up.check(files).files(0).complete());
  }
  TestServer restarted;
  Uploader up(restarted);
  EXPECT_FALSE(up.check(files).files(0).complete());
  auto made = up.make("gone", files);
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.status().message().find("do not survive a server restart"), std::string::npos)
      << made.status().message();
}

TEST(Uploads, LimitsPerClientInAllAndExpiryAreKept) {
  server::ServerConfig config;
  config.max_upload_bytes_per_client = 60000;
  config.max_upload_files_per_client = 3;
  config.upload_expiry_s = 1;
  TestServer server(config);
  Uploader up(server, "192.0.2.1");
  const auto files = read_files(water_paths(false));
  auto over = up.upload(files);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.status().code(), StatusCode::kResourceExhausted) << over.status().to_string();
  EXPECT_NE(over.status().message().find("--max-upload"), std::string::npos)
      << over.status().message();
  // Files beyond the count.
  Uploader other(server, "192.0.2.2");
  std::vector<client::LocalFile> small;
  for (int i = 0; i < 4; ++i) {
    client::LocalFile f;
    f.name = "f" + std::to_string(i);
    f.bytes = "bytes " + std::to_string(i);
    f.sha256 = client::sha256_hex(f.bytes);
    small.push_back(f);
  }
  auto four = other.upload(small);
  ASSERT_FALSE(four.ok());
  EXPECT_NE(four.status().message().find("--max-upload-files-per-client"), std::string::npos);
  // Unused by any scene, they go after the expiry; so does a cut upload never resumed.
  small.resize(2);
  Uploader third(server, "192.0.2.3");
  ASSERT_TRUE(third.upload(small).ok());
  EXPECT_TRUE(third.check(small).files(0).complete());
  client::LocalFile cut;
  cut.name = "cut";
  cut.bytes = "a file of twenty bytes";
  cut.sha256 = client::sha256_hex(cut.bytes);
  {
    grpc::ClientContext ctx;
    for (const auto& [k, v] : third.options.metadata) ctx.AddMetadata(k, v);
    v1::UploadResult result;
    auto writer = third.stub->Upload(&ctx, &result);
    v1::UploadChunk chunk;
    chunk.set_sha256(cut.sha256);
    chunk.set_size(static_cast<std::int64_t>(cut.bytes.size()));
    chunk.set_data(cut.bytes.substr(0, 6));
    chunk.set_name(cut.name);
    ASSERT_TRUE(writer->Write(chunk));
    writer->WritesDone();
    ASSERT_TRUE(writer->Finish().ok());
  }
  EXPECT_EQ(third.check({cut}).files(0).received(), 6);
  std::this_thread::sleep_for(std::chrono::milliseconds(2200));
  Uploader fourth(server, "192.0.2.4");
  (void)fourth.upload({small[1]});  // any upload runs the expiry
  EXPECT_FALSE(third.check(small).files(0).complete()) << "expired";
  EXPECT_EQ(third.check({cut}).files(0).received(), 0) << "the cut upload expired too";
}

TEST(Uploads, TheTotalBoundIsKeptAcrossClients) {
  const auto files = read_files(water_paths(false));
  const std::vector<client::LocalFile> half(files.begin(), files.begin() + 4);
  const std::vector<client::LocalFile> rest(files.begin() + 4, files.end());
  server::ServerConfig config;
  config.max_upload_bytes = 1000;  // room for the first half, not for the rest
  for (const auto& f : half) config.max_upload_bytes += f.bytes.size();
  TestServer server(config);
  Uploader a(server, "192.0.2.1"), b(server, "192.0.2.2");
  ASSERT_TRUE(a.upload(half).ok());
  auto over = b.upload(rest);
  ASSERT_FALSE(over.ok());
  EXPECT_NE(over.status().message().find("--max-upload-bytes"), std::string::npos)
      << over.status().message();
}

TEST(Uploads, TheMadeScenesJsonLoadsAgainAfterAnEdit) {
  TestServer server;
  Uploader up(server);
  const auto files = read_files(water_paths());
  ASSERT_TRUE(up.upload(files).ok());
  auto made = up.make("water", files);
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  std::string json = made->scene_json();
  const auto at = json.find("\"name\": \"water\"");
  ASSERT_NE(at, std::string::npos) << json.substr(0, 200);
  json.replace(at, 15, "\"name\": \"water-edited\"");
  grpc::ClientContext ctx;
  v1::LoadSceneRequest load;
  load.set_json(json);
  v1::SceneDescription d;
  const grpc::Status s = up.stub->LoadScene(&ctx, load, &d);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(d.name(), "water-edited");
  EXPECT_EQ(d.frame_count(), 4);
}

TEST(Uploads, BadFilesAndRequestsAreRefusedNamingWhatWasWrong) {
  TestServer server;
  Uploader up(server);
  client::LocalFile text;
  text.name = "notes.txt";
  text.bytes = "not a cube\n";
  text.sha256 = client::sha256_hex(text.bytes);
  ASSERT_TRUE(up.upload({text}).ok());
  auto made = up.make("notes", {text});
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.status().message().find("notes.txt"), std::string::npos)
      << made.status().message();
  EXPECT_EQ(made.status().code(), StatusCode::kInvalidArgument);
  auto empty = up.make("nothing", {});
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("no files"), std::string::npos);
  // Frames whose atoms differ: the psi4 water beside NWChem's HF.
  auto mixed =
      read_files({water_paths()[0], testing::test_data("uploads/nwchem-hf/hf-total.cube")});
  ASSERT_TRUE(up.upload(mixed).ok());
  auto differ = up.make("mixed", mixed);
  ASSERT_FALSE(differ.ok());
  EXPECT_NE(differ.status().message().find("hf-total.cube"), std::string::npos);
  // Nothing half-made is visible.
  grpc::ClientContext ctx;
  v1::ListScenesResponse list;
  ASSERT_TRUE(up.stub->ListScenes(&ctx, {}, &list).ok());
  EXPECT_EQ(list.scenes_size(), 1) << "only the built-in scene";
  // A chunk's own fields.
  grpc::ClientContext raw_ctx;
  v1::UploadResult result;
  auto writer = up.stub->Upload(&raw_ctx, &result);
  v1::UploadChunk chunk;
  chunk.set_sha256("../../etc/passwd");
  chunk.set_size(4);
  chunk.set_data("abcd");
  writer->Write(chunk);
  writer->WritesDone();
  const grpc::Status bad = writer->Finish();
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(bad.error_message().find("64 lowercase hex"), std::string::npos);
}

TEST(Uploads, FilesOfTheServersSceneFolderMakeASceneAndNoPathLeadsOutOfIt) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.file("scenes/hf"));
  std::filesystem::copy_file(testing::test_data("uploads/nwchem-hf/hf-total.cube"),
                             dir.file("scenes/hf/hf-total.cube"));
  server::ServerConfig config;
  config.scenes_dir = dir.file("scenes");
  TestServer server(config);
  Uploader up(server);
  auto make = [&](const std::string& file) {
    grpc::ClientContext ctx;
    v1::MakeSceneRequest request;
    request.set_name("from-folder");
    request.set_replace(true);
    request.add_files()->set_server_file(file);
    v1::MadeScene made;
    return up.stub->MakeScene(&ctx, request, &made);
  };
  const grpc::Status ok = make("hf/hf-total.cube");
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  for (const std::string& escape : {std::string("../scenes/hf/hf-total.cube"),
                                    testing::test_data("uploads/nwchem-hf/hf-total.cube")}) {
    const grpc::Status s = make(escape);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << escape;
  }
}

TEST(Uploads, AnNwchemDensityAloneMakesAOneFrameSceneWithoutColour) {
  TestServer server;
  Uploader up(server);
  const auto files = read_files({testing::test_data("uploads/nwchem-hf/hf-total.cube")});
  ASSERT_TRUE(up.upload(files).ok());
  auto made = up.make("hf", files);
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  EXPECT_EQ(made->description().frame_count(), 1);
  EXPECT_TRUE(has_guess(*made, "no ESP"));
  EXPECT_TRUE(has_guess(*made, "the longest (one frame"));
}

}  // namespace
}  // namespace hvc
