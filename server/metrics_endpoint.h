// /metrics over HTTP (Boost.Beast) on a port of its own, for Prometheus to scrape: a GET of
// /metrics answers the text `body` makes at that moment; anything else is 404 or 405. One I/O
// thread; every connection has a deadline, so a client that stalls never holds it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "core/util/status.h"

namespace hvc::server {

class MetricsEndpoint {
 public:
  // `listen` is HOST:PORT (PORT 0 picks a free one).
  static StatusOr<std::unique_ptr<MetricsEndpoint>> start(const std::string& listen,
                                                          std::function<std::string()> body);
  ~MetricsEndpoint();
  int port() const;
  void stop();

 private:
  struct Impl;
  explicit MetricsEndpoint(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hvc::server
