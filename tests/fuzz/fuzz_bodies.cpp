#include "fuzz/fuzz_bodies.h"

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <memory>
#include <sstream>
#include <string>

#include "client/web/input_checks.h"
#include "client/web/page_assets.h"
#include "client/web/url_path.h"
#include "client/web/wire.h"
#include "core/audio/probe_sonifier.h"
#include "core/chem/basis_evaluation.h"
#include "core/chem/fchk_io.h"
#include "core/chem/molden_io.h"
#include "core/field/cube_io.h"
#include "core/scene/scene.h"
#include "core/series/manifest_files.h"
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

namespace {

void gateway_http(std::string_view bytes) {
  namespace http = boost::beast::http;
  http::request_parser<http::string_body> parser;
  parser.body_limit(64 * 1024);  // as the gateway's HttpSession
  boost::beast::error_code ec;
  std::size_t used = 0;
  while (!ec && used < bytes.size() && !parser.is_done()) {
    const std::size_t n =
        parser.put(boost::asio::buffer(bytes.data() + used, bytes.size() - used), ec);
    if (n == 0) break;
    used += n;
  }
  if (!ec && !parser.is_done()) parser.put_eof(ec);
  if (ec || !parser.is_done()) return;
  const auto& request = parser.get();
  const auto host = request[http::field::host];
  const auto origin = request[http::field::origin];
  const std::string_view host_text(host.data(), host.size());
  const std::vector<std::string> names = {"class.example", "[::1]:8080"};
  if (!web::host_allowed(host_text, names)) return;
  (void)web::origin_allowed(std::string_view(origin.data(), origin.size()), host_text,
                            {"https://class.example"});
  const std::string target(request.target().data(), request.target().size());
  const std::string path = target.substr(0, target.find('?'));
  const std::string scenes = "/api/scenes/";
  if (path.rfind(scenes, 0) == 0) {
    (void)web::decode_path_segment(path.substr(scenes.size()));
  } else {
    (void)web::find_page_file(path, "");
  }
}

}  // namespace

void gateway(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t which = data[0] % 3;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (which) {
    case 0: {
      auto update = web::decode_update(bytes);
      web::TabLimits limits;
      if (update.ok()) (void)web::check_tab_update(*update, limits);
      break;
    }
    case 1:
      gateway_http(bytes);
      break;
    default:
      (void)web::host_allowed(bytes, {"class.example"});
      break;
  }
}

void wavefunction(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t which = data[0] % 3;
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (which == 2) {
    std::istringstream in(text);
    (void)read_xyz_trajectory(in, "fuzz.xyz");
    return;
  }
  auto w = which == 0 ? read_molden_text(std::move(text), "fuzz.molden")
                      : read_fchk_text(std::move(text), "fuzz.fchk");
  // Evaluating is bounded here so that a fuzzer's huge basis cannot time out one input.
  if (!w.ok() || w->function_count() > 200) return;
  for (const auto& s : w->shells) {
    if (s.exponents.size() > 30) return;
  }
  auto basis = prepare_evaluation(*w);
  if (!basis.ok()) return;
  (void)density_at(*basis, Vec3d{0.3, -0.2, 0.1});
  (void)esp_at(*basis, Vec3d{0.3, -0.2, 0.1});
}

}  // namespace hvc::fuzz
