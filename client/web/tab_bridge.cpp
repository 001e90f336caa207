#include "client/web/tab_bridge.h"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>

#include "client/web/http_session.h"
#include "client/web/input_checks.h"

namespace hvc::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace v1 = hvcast::v1;

namespace {
constexpr std::size_t kMaxUpdateBytes = 64 * 1024;
constexpr std::size_t kMaxWaitingUpdates = 64;  // a page flooding a slow server is told so
}  // namespace

// The Interact stream, on gRPC's callback API: reads run back to back (the gateway drops frames
// itself, toward slow tabs), writes go one at a time in order. A hold keeps the call open while
// the tab may still write; it is released once, when the server ends the stream or the tab goes.
class TabBridge::Call : public grpc::ClientBidiReactor<v1::ClientUpdate, v1::ServerEvent> {
 public:
  // `session_id`: the shared session the tab attaches to, sent as metadata so that a proxy in
  // front of several servers routes the stream to the one holding it.
  Call(std::shared_ptr<TabBridge> tab, const std::string& session_id) : tab_(std::move(tab)) {
    tab_->gateway_->channel.prepare(ctx_);
    // Both values were checked (check_tab_update; an IP address): gRPC aborts on bad metadata.
    if (!session_id.empty()) ctx_.AddMetadata("hvcast-session", session_id);
    if (!tab_->peer_address_.empty()) {
      ctx_.AddMetadata(kOnBehalfOfMetadata, tab_->peer_address_);
    }
    tab_->connection_->stub->async()->Interact(&ctx_, this);
    StartRead(&event_);
    AddHold();
    StartCall();
  }

  // From the tab's strand. False when too many updates wait (the page is told).
  bool write(v1::ClientUpdate update) {
    std::lock_guard lock(mutex_);
    if (hold_released_) return true;  // the stream is ending; its status will say why
    if (waiting_.size() >= kMaxWaitingUpdates) return false;
    waiting_.push_back(std::move(update));
    if (waiting_.size() == 1) StartWrite(&waiting_.front());
    return true;
  }

  void cancel() {
    ctx_.TryCancel();
    release_hold();
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      release_hold();
      return;
    }
    TabMessage m = encode_event(event_, steady_now_us());
    asio::post(tab_->ws_.get_executor(),
               [tab = tab_, m = std::move(m)]() mutable { tab->deliver(std::move(m)); });
    StartRead(&event_);
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard lock(mutex_);
    waiting_.pop_front();
    if (!ok) {
      waiting_.clear();  // the stream is broken; its read side ends it
      return;
    }
    if (!waiting_.empty()) StartWrite(&waiting_.front());
  }

  // On a gRPC thread: the tab goes to its strand and the call lets go of everything before it
  // ends, since the gateway may then destroy the io_context the tab's socket lives on.
  void OnDone(const grpc::Status& s) override {
    {
      std::lock_guard lock(tab_->call_mutex_);
      tab_->call_ = nullptr;
      tab_->call_ended_ = true;
    }
    GatewayContext& gateway = *tab_->gateway_;
    const auto executor = tab_->ws_.get_executor();
    asio::post(executor, [tab = std::move(tab_), code = int(s.error_code()),
                          message = s.error_message()] { tab->on_call_done(code, message); });
    delete this;
    gateway.calls.end();
  }

 private:
  void release_hold() {
    std::lock_guard lock(mutex_);
    if (hold_released_) return;
    hold_released_ = true;
    RemoveHold();
  }

  std::shared_ptr<TabBridge> tab_;
  grpc::ClientContext ctx_;
  v1::ServerEvent event_;
  std::mutex mutex_;
  std::deque<v1::ClientUpdate> waiting_;  // front: the write in flight
  bool hold_released_ = false;
};

TabBridge::TabBridge(beast::tcp_stream stream, std::shared_ptr<GatewayContext> gateway)
    : ws_(std::move(stream)),
      gateway_(std::move(gateway)),
      outbox_(50, gateway_->config.max_waiting_messages, gateway_->config.max_waiting_bytes) {
  beast::error_code ec;
  const auto endpoint = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  if (!ec) peer_address_ = endpoint.address().to_string();
  peer_ = ec ? "?" : peer_address_ + ":" + std::to_string(endpoint.port());
}

TabBridge::~TabBridge() {
  if (counted_) --gateway_->stats.tabs_open;
  if (connection_) gateway_->tab_connections.give_back(std::move(*connection_));
  std::lock_guard lock(gateway_->tabs_mutex);
  gateway_->tabs.erase(this);
}

void TabBridge::start(beast::http::request<beast::http::string_body> upgrade) {
  {
    std::lock_guard lock(gateway_->tabs_mutex);
    gateway_->tabs[this] = weak_from_this();
  }
  ++gateway_->stats.tabs_open;
  ++gateway_->stats.tabs_total;
  counted_ = true;
  beast::get_lowest_layer(ws_).expires_never();  // the WebSocket's own timeouts from here on
  websocket::stream_base::timeout timeouts =
      websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeouts.idle_timeout = std::chrono::seconds(60);  // a vanished tab (a closed laptop) is noticed
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(beast::http::field::server, "hvcast-web"); }));
  ws_.read_message_max(kMaxUpdateBytes);
  ws_.async_accept(upgrade,
                   [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void TabBridge::cancel() {
  {  // here, not on the strand: the gateway may stop its threads before the strand runs again
    std::lock_guard lock(call_mutex_);
    if (call_ != nullptr) call_->cancel();
  }
  // The socket closes outright, also where the cancelled call's end began a closing handshake
  // first: a stopping gateway waits for no tab.
  asio::post(ws_.get_executor(), [self = shared_from_this()] {
    self->gone_ = true;
    beast::error_code ignored;
    beast::get_lowest_layer(self->ws_).socket().close(ignored);
  });
}

void TabBridge::on_accept(beast::error_code ec) {
  if (ec) {
    spdlog::info("tab {}: WebSocket handshake failed: {}", peer_, ec.message());
    gone_ = true;
    return;
  }
  spdlog::info("tab {}: opened", peer_);
  read_next();  // the stream opens with the tab's first update (its attach)
}

void TabBridge::read_next() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->on_read(ec);
  });
}

void TabBridge::on_read(beast::error_code ec) {
  if (ec) {
    if (ec != websocket::error::closed && ec != asio::error::operation_aborted) {
      spdlog::info("tab {}: {}", peer_, ec.message());
    }
    tab_gone();
    return;
  }
  const std::string text = beast::buffers_to_string(read_buffer_.data());
  read_buffer_.consume(read_buffer_.size());
  if (!ws_.got_text()) {
    ++gateway_->stats.updates_refused;
    deliver(text_message(gateway_error_message("updates are text: one JSON ClientUpdate each")));
  } else {
    forward_update(text);
  }
  read_next();
}

void TabBridge::forward_update(const std::string& json) {
  auto update = decode_update(json);
  Status checked = update.status();
  if (checked.ok()) checked = check_tab_update(*update, gateway_->config.tab_limits);
  if (!checked.ok()) {
    ++gateway_->stats.updates_refused;
    deliver(text_message(gateway_error_message(checked.message())));
    return;
  }
  bool accepted = true, stopping = false;
  {
    std::lock_guard lock(call_mutex_);
    if (call_ == nullptr && !call_ended_) {
      if (gateway_->calls.begin()) {  // the Call ends it
        const std::string session = update->has_attach() ? update->attach().session_id() : "";
        if (!connection_) connection_ = gateway_->tab_connections.take(gateway_->channel);
        call_ = new Call(shared_from_this(), session);
      } else {
        stopping = call_ended_ = true;
      }
    }
    if (call_ != nullptr) accepted = call_->write(std::move(*update));
  }
  if (stopping) {
    ++gateway_->stats.updates_refused;
    deliver(text_message(gateway_error_message("the gateway is stopping")));
    return;
  }
  if (accepted) {
    ++gateway_->stats.updates_forwarded;
  } else {
    ++gateway_->stats.updates_refused;
    deliver(text_message(
        gateway_error_message("updates arrive faster than the server takes them; this one "
                              "was dropped")));
  }
}

void TabBridge::deliver(TabMessage message) {
  if (gone_) return;
  const auto frames_dropped = outbox_.frames_dropped(), audio_dropped = outbox_.audio_dropped();
  if (!outbox_.push(std::move(message))) {
    close_unread();
    return;
  }
  gateway_->stats.frames_dropped += outbox_.frames_dropped() - frames_dropped;
  gateway_->stats.audio_dropped += outbox_.audio_dropped() - audio_dropped;
  if (!writing_) write_next();
}

void TabBridge::write_next() {
  if (gone_) return;
  writing_ = outbox_.pop();
  if (!writing_) {
    if (closing_) {
      gone_ = true;
      ws_.async_close(websocket::close_code::normal,
                      [self = shared_from_this()](beast::error_code) {});
    }
    return;
  }
  ws_.binary(writing_->binary);
  ws_.async_write(asio::buffer(writing_->bytes),
                  [self = shared_from_this()](beast::error_code ec, std::size_t bytes) {
                    self->on_write(ec, bytes);
                  });
}

void TabBridge::on_write(beast::error_code ec, std::size_t bytes) {
  if (ec) {
    writing_.reset();
    tab_gone();
    return;
  }
  auto& stats = gateway_->stats;
  stats.bytes_to_tabs += bytes;
  if (writing_->is_frame) {
    ++stats.frames_forwarded;
    stats.record_frame_delay(steady_now_us() - writing_->received_us);
  } else if (writing_->is_audio) {
    ++stats.audio_forwarded;
  }
  writing_.reset();
  write_next();
}

void TabBridge::on_call_done(int grpc_code, const std::string& message) {
  if (gone_) return;
  if (grpc_code != 0) spdlog::info("tab {}: the server ended the stream: {}", peer_, message);
  deliver(text_message(closed_message(grpc_code, message)));
  closing_ = true;
  if (!writing_) write_next();
}

void TabBridge::tab_gone() {
  if (!gone_) spdlog::info("tab {}: closed", peer_);
  gone_ = true;
  std::lock_guard lock(call_mutex_);
  if (call_ != nullptr) call_->cancel();
}

// The tab has stopped reading while its messages pile up: it cannot be told (it reads nothing),
// so it is closed outright, its waiting messages freed and its stream cancelled.
void TabBridge::close_unread() {
  ++gateway_->stats.tabs_closed_unread;
  spdlog::warn(
      "tab {}: closed: {} messages ({} bytes) wait for it, over the gateway's bound "
      "(it is not reading)",
      peer_, outbox_.size(), outbox_.bytes());
  outbox_.clear();
  gone_ = true;
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
  std::lock_guard lock(call_mutex_);
  if (call_ != nullptr) call_->cancel();
}

}  // namespace hvc::web
