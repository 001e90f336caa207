// Writes the request target's seed corpus (tests/data/fuzz/request/): one valid request of
// each kind the body reads, as the selector byte and the message's protobuf bytes, so the fuzzer
// starts from inputs that get past parsing. Run: hvcast-fuzz-seeds DIR.
#include <cstdio>
#include <fstream>
#include <string>

#include "hvcast/v1/service.pb.h"

namespace v1 = hvcast::v1;

namespace {

void write(const std::string& dir, const std::string& name, char which,
           const google::protobuf::Message& m) {
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out << which << m.SerializeAsString();
}

v1::Camera orbit(double az) {
  v1::Camera c;
  c.set_frame_scene(true);
  c.set_azimuth_deg(az);
  c.set_elevation_deg(20);
  return c;
}

v1::ImageOptions image(int w, int h, v1::Quality q) {
  v1::ImageOptions o;
  o.set_width(w);
  o.set_height(h);
  o.set_quality(q);
  o.set_jpeg_quality(85);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hvcast-fuzz-seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  v1::FrameRequest frame;
  frame.set_scene("hcn-hnc");
  frame.set_time(0.4);
  *frame.mutable_camera() = orbit(30);
  *frame.mutable_image() = image(320, 240, v1::FINAL);
  frame.mutable_effects()->set_set(true);
  frame.mutable_effects()->mutable_effects()->set_optical_model(v1::Effects::SINGLE_SCATTERING);
  write(dir, "frame", 0, frame);

  v1::SequenceRequest seq;
  seq.set_scene("hcn-hnc");
  seq.set_time_to(1.0);
  seq.set_frame_count(4);
  seq.set_orbit_deg(90);
  *seq.mutable_image() = image(64, 48, v1::DRAFT);
  seq.set_audio_probe("bond:N-C");
  seq.set_audio_seconds(1.0);
  write(dir, "sequence", 1, seq);

  v1::CreateSessionRequest create;
  create.set_scene("hcn-hnc");
  create.set_time(0.5);
  *create.mutable_image() = image(160, 120, v1::INTERACTIVE);
  write(dir, "create", 2, create);

  v1::ClientUpdate attach;
  attach.set_client_sequence(1);
  attach.mutable_attach()->set_scene("hcn-hnc");
  attach.mutable_attach()->set_probe("nc-bond");
  *attach.mutable_attach()->mutable_image() = image(96, 72, v1::INTERACTIVE);
  write(dir, "attach", 3, attach);
  v1::ClientUpdate camera;
  camera.set_client_sequence(2);
  *camera.mutable_camera() = orbit(120);
  write(dir, "camera", 3, camera);
  v1::ClientUpdate play;
  play.mutable_play()->set_rate(0.5);
  play.mutable_play()->set_loop(true);
  write(dir, "play", 3, play);
  v1::ClientUpdate probe;
  probe.set_probe("ray:0,0,-10:0,0,1");
  write(dir, "probe", 3, probe);

  v1::LoadSceneRequest load;
  load.mutable_scene()->set_name("mine");
  load.mutable_scene()->set_series("builtin:hcn-hnc");
  write(dir, "load", 4, load);
  v1::UnloadSceneRequest unload;
  unload.set_scene("mine");
  write(dir, "unload", 5, unload);
  return 0;
}
