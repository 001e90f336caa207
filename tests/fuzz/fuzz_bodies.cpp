#include "fuzz/fuzz_bodies.h"

#include <memory>
#include <string>

#include "core/audio/probe_sonifier.h"
#include "core/field/cube_io.h"
#include "core/scene/scene.h"
#include "core/util/json_message.h"
#include "core/util/log.h"
#include "server/request_mapping.h"
#include "server/session.h"

namespace hvc::fuzz {
namespace {

// What every input reuses: the built-in scene, and one session on it with no stream attached
// (so an update changes its view and nothing renders).
struct Fixture {
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<Backend> backend;
  std::unique_ptr<server::DevicePool> devices;
  std::shared_ptr<server::ServedScene> served;
  server::ServerConfig config;
  server::Metrics metrics;
  std::unique_ptr<server::BufferPool> pool;
  std::unique_ptr<server::FramePipeline> pipeline;
  std::shared_ptr<server::Session> session;

  Fixture() {
    log::init("off");
    auto loaded = load_builtin_scene("hcn-hnc");
    if (!loaded.ok()) std::abort();  // the fuzzers run from the source tree
    scene = std::make_shared<const Scene>(*std::move(loaded));
    backend = make_cpu_backend();
    served = std::make_shared<server::ServedScene>();
    served->scene = scene;
    devices = std::make_unique<server::DevicePool>(*backend);
    served->devices = devices.get();
    pool = std::make_unique<server::BufferPool>(metrics, 0);
    pipeline = std::make_unique<server::FramePipeline>(1, 1, 1, metrics, *pool);
    server::SessionView view;
    view.camera = *server::camera_from_proto(
        [] {
          hvcast::v1::Camera c;
          c.set_frame_scene(true);
          return c;
        }(),
        *scene);
    session =
        std::make_shared<server::Session>("fuzz", false, served, view, *pipeline, metrics, config);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

template <typename Message>
bool parse(const std::uint8_t* data, std::size_t size, Message& m) {
  return m.ParseFromArray(data, static_cast<int>(size));
}

// The server's own request mappings (server/request_mapping.h), as its RPCs call them.
void check_update(const hvcast::v1::ClientUpdate& u) {
  Fixture& f = fixture();
  if (u.has_attach()) {
    const auto& a = u.attach();
    (void)server::session_view_from_proto(a, *f.scene, f.config, BackendKind::kCpu, "attach.");
    if (!a.probe().empty()) (void)find_or_parse_probe(*f.scene, a.probe());
    return;
  }
  (void)f.session->apply(u);
}

}  // namespace

void prepare() { (void)fixture(); }

void cube_reader(const std::uint8_t* data, std::size_t size) {
  CubeReadOptions options;
  options.max_bytes = std::size_t(64) << 20;  // a fuzzer's memory, not a real file's
  (void)read_cube_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.cube",
                       options);
}

void scene_json(const std::uint8_t* data, std::size_t size) {
  hvcast::v1::Scene spec;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!parse_json_message(text, spec, "fuzz.json").ok()) return;
  (void)compile_scene(spec, fixture().scene->series);
}

void request(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t which = data[0] % 6;
  ++data;
  --size;
  switch (which) {
    case 0: {
      hvcast::v1::FrameRequest r;
      server::ImageSettings image;
      if (parse(data, size, r)) {
        (void)server::render_request_from_proto(r, *fixture().scene, fixture().config,
                                                BackendKind::kCpu, image);
      }
      break;
    }
    case 1: {
      hvcast::v1::SequenceRequest r;
      if (parse(data, size, r)) {
        (void)server::sequence_from_proto(r, *fixture().scene, fixture().config, BackendKind::kCpu);
      }
      break;
    }
    case 2: {
      hvcast::v1::CreateSessionRequest r;
      if (parse(data, size, r)) {
        (void)server::session_view_from_proto(r, *fixture().scene, fixture().config,
                                              BackendKind::kCpu);
      }
      break;
    }
    case 3: {
      hvcast::v1::ClientUpdate u;
      if (parse(data, size, u)) check_update(u);
      break;
    }
    case 4: {
      hvcast::v1::LoadSceneRequest r;
      if (parse(data, size, r) && r.has_scene())
        (void)compile_scene(r.scene(), fixture().scene->series);
      break;
    }
    default: {
      hvcast::v1::UnloadSceneRequest r;
      if (parse(data, size, r)) (void)quote_input(r.scene());
      break;
    }
  }
}

}  // namespace hvc::fuzz
