// /metrics in Prometheus' text format: counters move with what the server does, refusals carry
// their reason, histograms are cumulative, and the endpoint answers nothing but /metrics.
#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <map>
#include <sstream>

#include "server/metrics_text.h"
#include "server/server_support.h"

namespace hvc {
namespace {

namespace v1 = hvcast::v1;
namespace http = boost::beast::http;

struct Reply {
  int status = 0;
  std::string content_type, body;
};

Reply get(int port, const std::string& target) {
  boost::asio::io_context io;
  boost::beast::tcp_stream stream(io);
  stream.connect({boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)});
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(stream, req);
  boost::beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]),
          res.body()};
}

// Every sample line: "name{labels}" -> value.
std::map<std::string, double> samples(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.rfind(' ');
    out[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return out;
}

TEST(Metrics, CountersFollowTheServersWorkAndRefusalsCarryTheirReason) {
  server::ServerConfig config;
  config.metrics_listen = "127.0.0.1:0";
  testing::TestServer server(config);
  const int port = server.server().metrics_port();
  ASSERT_GT(port, 0);
  auto before = samples(get(port, "/metrics").body);
  EXPECT_EQ(before["hvcast_frames_rendered_total"], 0);

  auto stub = server.stub();
  for (const char* scene : {"hcn-hnc", "no-such-scene"}) {
    grpc::ClientContext ctx;
    testing::set_deadline(ctx, 30);
    v1::FrameRequest req;
    req.set_scene(scene);
    req.mutable_image()->set_width(64);
    req.mutable_image()->set_height(48);
    req.mutable_camera()->set_frame_scene(true);
    v1::Frame frame;
    const grpc::Status status = stub->RenderFrame(&ctx, req, &frame);
    EXPECT_EQ(status.ok(), std::string(scene) == "hcn-hnc") << status.error_message();
  }
  const Reply reply = get(port, "/metrics");
  EXPECT_EQ(reply.status, 200);
  EXPECT_NE(reply.content_type.find("text/plain; version=0.0.4"), std::string::npos);
  auto after = samples(reply.body);
  EXPECT_EQ(after["hvcast_frames_rendered_total"], 1);
  EXPECT_EQ(after["hvcast_frames_sent_total"], 1);
  EXPECT_EQ(after["hvcast_requests_refused_total{reason=\"NOT_FOUND\"}"], 1);
  EXPECT_EQ(after["hvcast_render_seconds_count"], 1);
  EXPECT_GT(after["hvcast_render_seconds_sum"], 0);
  EXPECT_EQ(after["hvcast_render_seconds_bucket{le=\"+Inf\"}"], 1);
  EXPECT_EQ(after["hvcast_encode_seconds_count"], 1);
  EXPECT_NE(reply.body.find("hvcast_info{backend=\"cpu"), std::string::npos);
  EXPECT_NE(reply.body.find("# TYPE hvcast_render_seconds histogram"), std::string::npos);
  EXPECT_EQ(after.count("hvcast_gpu_memory_used_bytes"), 0u) << "the CPU backend has no device";

  EXPECT_EQ(get(port, "/").status, 404);
  EXPECT_EQ(get(port, "/metrics?x=1").status, 200);
}

TEST(Metrics, HistogramBucketsAreCumulativeAndLabelsAreEscaped) {
  server::Metrics m;
  for (double ms : {0.1, 3.0, 3.0, 70.0, 9000.0}) m.render_ms.observe(ms);
  m.refuse(static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED));
  m.refuse(server::kRefusedByRateLimit);
  server::MetricsGauges g;
  g.backend = "cuda (\"H100\")\\x";
  g.gpu_memory_used_bytes = 10;
  g.gpu_memory_total_bytes = 80;
  const std::string text = server::prometheus_text(m, g);
  auto s = samples(text);
  double last = 0;
  for (const char* le : {"0.0005", "0.001", "0.002", "0.005", "0.01", "0.02", "0.05", "0.1", "0.2",
                         "0.5", "1", "5", "+Inf"}) {
    const double v = s[std::string("hvcast_render_seconds_bucket{le=\"") + le + "\"}"];
    EXPECT_GE(v, last) << le;
    last = v;
  }
  EXPECT_EQ(s["hvcast_render_seconds_bucket{le=\"0.005\"}"], 3);
  EXPECT_EQ(s["hvcast_render_seconds_bucket{le=\"5\"}"], 4);
  EXPECT_EQ(last, 5);
  EXPECT_NEAR(s["hvcast_render_seconds_sum"], 9.0761, 1e-9);
  EXPECT_EQ(s["hvcast_requests_refused_total{reason=\"RESOURCE_EXHAUSTED\"}"], 1);
  EXPECT_EQ(s["hvcast_requests_refused_total{reason=\"update_rate_limit\"}"], 1);
  EXPECT_EQ(s["hvcast_gpu_memory_total_bytes"], 80);
  EXPECT_NE(text.find("backend=\"cuda (\\\"H100\\\")\\\\x\""), std::string::npos) << text;
}

TEST(Metrics, ABadListenAddressIsAnErrorNamingTheFlag) {
  for (const char* bad : {"nohost", "127.0.0.1:99999", "not-an-ip:9090"}) {
    auto e = server::MetricsEndpoint::start(bad, [] { return std::string(); });
    ASSERT_FALSE(e.ok()) << bad;
    EXPECT_NE(e.status().message().find("--metrics-listen"), std::string::npos)
        << e.status().message();
  }
}

}  // namespace
}  // namespace hvc
