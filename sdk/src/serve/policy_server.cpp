// Boost.Beast transport of the policy server (the protocol is in policy_server.hpp). Each
// connection is a Session on its own strand; requests go to one inference thread through a FIFO
// queue and come back to the session's strand as replies.
#include "vtla/serve/policy_server.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "vtla/core/error.hpp"

namespace vtla::serve {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

RequestHandler::~RequestHandler() = default;

namespace {

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void default_log(const std::string& line) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", std::localtime(&now));
  std::fprintf(stderr, "[serve %s] %s\n", stamp, line.c_str());
}

// openpi's close reason after the error text frame.
constexpr const char* kErrorCloseReason = "Internal server error. Traceback included in previous frame.";

}  // namespace

class Session;

struct Job {
  std::shared_ptr<Session> session;
  std::string request;
  RequestTiming timing;
};

struct PolicyServer::Impl {
  std::shared_ptr<RequestHandler> handler;
  ServerOptions options;
  std::optional<tcp::acceptor> acceptor;
  std::vector<std::thread> io_threads;
  int bound_port = 0;
  std::string metadata;  // made once on the inference thread, before the first accept

  std::mutex log_mutex;
  void log(const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    if (options.log) options.log(line);
    else default_log(line);
  }

  // The inference queue. `inference` is held by whoever runs the handler: the worker for queued
  // requests, or an I/O thread that found the queue empty and the worker idle and runs the request
  // itself (two thread hand-offs fewer; only with 2+ I/O threads, so one is always free for the
  // network). Either way one request at a time, in arrival order.
  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<Job> queue;
  bool stopping = false, worker_busy = false;
  std::mutex inference;
  std::thread worker;
  // Queues the job, or returns true with `inference` locked when the caller may run it now.
  bool submit_or_claim(Job& job) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      if (stopping) return false;
      if (options.io_threads >= 2 && queue.empty() && !worker_busy && inference.try_lock()) return true;
      queue.push_back(std::move(job));
    }
    queue_cv.notify_one();
    return false;
  }
  // The handler's answer: {reply, ""} or {"", error message}.
  std::pair<std::string, std::string> run(const Job& job) {
    try {
      return {handler->handle(job.request, job.timing), ""};
    } catch (const std::exception& e) {
      return {"", *e.what() ? e.what() : "the request failed"};
    }
  }
  void work();

  std::atomic<uint64_t> connections{0}, open_connections{0}, requests{0}, refused{0}, rejected{0}, dropped{0},
      health_checks{0};
  std::atomic<bool> stopped{false};
  void accept();

  // Last, so it goes first: the sessions its pending handlers still hold die while the counters
  // they touch are alive.
  net::io_context ioc;
  ~Impl() { acceptor.reset(); }  // before the io_context it was made on
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, PolicyServer::Impl& server) : stream_(std::move(socket)), server_(server) {
    beast::error_code ec;
    // Replies are small and latency-bound: without this, Nagle's algorithm meeting the client's
    // delayed ACK holds each reply ~40 ms on loopback.
    stream_.socket().set_option(tcp::no_delay(true), ec);
    const auto ep = stream_.socket().remote_endpoint(ec);
    peer_ = ec ? std::string("?") : ep.address().to_string() + ":" + std::to_string(ep.port());
  }
  ~Session() {
    if (counted_) --server_.open_connections;
  }

  void start() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_http(); });
  }

  // The inference thread's answer, run on this session's strand.
  void reply(std::string payload, std::string error) {
    net::post(ws_->get_executor(), [self = shared_from_this(), payload = std::move(payload), error = std::move(error)]() mutable {
      if (error.empty()) self->send_reply(std::move(payload));
      else self->send_error(std::move(error));
    });
  }

 private:
  void read_http() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(64 * 1024);
    stream_.expires_after(seconds(server_.options.handshake_timeout_s));
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, size_t) { self->on_http(ec); });
  }

  void on_http(beast::error_code ec) {
    if (ec) {
      if (ec != http::error::end_of_stream) {
        ++server_.rejected;
        server_.log(peer_ + ": no valid HTTP request (" + ec.message() + ")");
      }
      return;
    }
    http::request<http::string_body> req = parser_->release();
    if (!websocket::is_upgrade(req)) {
      if (req.method() == http::verb::get && req.target() == "/healthz") {
        ++server_.health_checks;
        return respond(req, http::status::ok, "OK\n");
      }
      ++server_.rejected;
      return respond(req, http::status::upgrade_required, "Upgrade Required: this is a WebSocket policy server (GET /healthz for health)\n");
    }
    const std::string& key = server_.options.api_key;
    if (!key.empty() && std::string(req[http::field::authorization]) != "Api-Key " + key) {
      ++server_.rejected;
      server_.log(peer_ + ": refused at handshake: " +
                  (req[http::field::authorization].empty() ? "no Authorization header" : "wrong API key"));
      return respond(req, http::status::unauthorized, "Unauthorized: send `Authorization: Api-Key <key>`\n");
    }
    if (server_.open_connections.load() >= server_.options.max_connections) {
      ++server_.rejected;
      server_.log(peer_ + ": refused at handshake: " + std::to_string(server_.options.max_connections) + " connections open");
      return respond(req, http::status::service_unavailable, "Too many connections\n");
    }
    ws_.emplace(std::move(stream_));
    beast::get_lowest_layer(*ws_).expires_never();  // the WebSocket timeouts take over
    websocket::stream_base::timeout timeouts;
    timeouts.handshake_timeout = seconds(server_.options.handshake_timeout_s);
    timeouts.idle_timeout = seconds(server_.options.idle_timeout_s);
    timeouts.keep_alive_pings = true;
    ws_->set_option(timeouts);
    ws_->set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "vtla-serve"); }));
    ws_->read_message_max(server_.options.max_message_bytes ? server_.options.max_message_bytes : 0);
    ws_->auto_fragment(false);
    ws_->async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void respond(const http::request<http::string_body>& req, http::status status, const std::string& body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "vtla-serve");
    res->set(http::field::content_type, "text/plain");
    res->keep_alive(false);
    res->body() = body;
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      ++server_.rejected;
      server_.log(peer_ + ": WebSocket handshake failed (" + ec.message() + ")");
      return;
    }
    counted_ = true;
    ++server_.open_connections;
    ++server_.connections;
    server_.log(peer_ + ": connected");
    ws_->binary(true);
    out_ = server_.metadata;
    ws_->async_write(net::buffer(out_), [self = shared_from_this()](beast::error_code ec, size_t) { self->on_written(ec); });
  }

  void on_written(beast::error_code ec) {
    if (ec) return lost("sending", ec);
    if (have_turn_) prev_total_ms_ = ms_since(turn_start_);
    turn_start_ = Clock::now();
    have_turn_ = true;
    buffer_.consume(buffer_.size());
    ws_->async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == websocket::error::closed) {
      server_.log(peer_ + ": closed after " + std::to_string(served_) + " requests");
      return;
    }
    if (ec) return lost("reading", ec);
    if (ws_->got_text()) return send_error("expected a binary frame holding a msgpack map, got a text frame");
    Job job{shared_from_this(), beast::buffers_to_string(buffer_.data()), RequestTiming{}};
    buffer_.consume(buffer_.size());
    if (served_ > 0) job.timing.prev_total_ms = prev_total_ms_;
    if (!server_.submit_or_claim(job)) return;  // the worker answers through reply()
    auto [payload, error] = server_.run(job);
    server_.inference.unlock();
    if (error.empty()) send_reply(std::move(payload));
    else send_error(std::move(error));
  }

  void send_reply(std::string payload) {
    ++served_;
    ++server_.requests;
    out_ = std::move(payload);
    ws_->binary(true);
    ws_->async_write(net::buffer(out_), [self = shared_from_this()](beast::error_code ec, size_t) { self->on_written(ec); });
  }

  void send_error(std::string message) {
    ++server_.refused;
    server_.log(peer_ + ": request " + std::to_string(served_ + 1) + " refused: " + message);
    out_ = std::move(message);
    ws_->text(true);
    ws_->async_write(net::buffer(out_), [self = shared_from_this()](beast::error_code ec, size_t) {
      if (ec) return;
      self->ws_->async_close(websocket::close_reason(websocket::close_code::internal_error, kErrorCloseReason),
                             [self](beast::error_code) {});
    });
  }

  void lost(const char* doing, beast::error_code ec) {
    ++server_.dropped;
    std::string why = ec.message();
    if (ec == beast::error::timeout) why = "no frame or pong for " + std::to_string(server_.options.idle_timeout_s) + " s";
    else if (ec == websocket::error::message_too_big)
      why = "a message over the " + std::to_string(server_.options.max_message_bytes) + "-byte cap (closed with 1009)";
    server_.log(peer_ + ": dropped while " + doing + " after " + std::to_string(served_) + " requests: " + why);
  }

  beast::tcp_stream stream_;
  std::optional<websocket::stream<beast::tcp_stream>> ws_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  PolicyServer::Impl& server_;
  std::string peer_, out_;
  bool counted_ = false, have_turn_ = false;
  Clock::time_point turn_start_;
  double prev_total_ms_ = -1;
  uint64_t served_ = 0;
};

void PolicyServer::Impl::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(queue_mutex);
      queue_cv.wait(lock, [&] { return stopping || !queue.empty(); });
      if (stopping) return;
      job = std::move(queue.front());
      queue.pop_front();
      worker_busy = true;
    }
    std::pair<std::string, std::string> answer;
    {
      std::lock_guard<std::mutex> lock(inference);
      answer = run(job);
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      worker_busy = false;
    }
    job.session->reply(std::move(answer.first), std::move(answer.second));
  }
}

void PolicyServer::Impl::accept() {
  acceptor->async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (stopped) return;
    if (!ec) std::make_shared<Session>(std::move(socket), *this)->start();
    else log(std::string("accept failed: ") + ec.message());
    accept();
  });
}

PolicyServer::PolicyServer(std::shared_ptr<RequestHandler> handler, ServerOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!handler) throw Error("serve", "no request handler");
  impl_->handler = std::move(handler);
  impl_->options = std::move(options);
  if (impl_->options.io_threads < 1) throw Error("serve", "io_threads must be at least 1");
}

PolicyServer::~PolicyServer() { stop(); }

void PolicyServer::start() {
  Impl& s = *impl_;
  if (s.acceptor) throw Error("serve", "the server is running already");
  s.metadata = s.handler->metadata();
  const std::string where = s.options.host + ":" + std::to_string(s.options.port);
  beast::error_code ec;
  const auto address = net::ip::make_address(s.options.host, ec);
  if (ec) throw Error("serve", "'" + s.options.host + "' is not an IP address (" + ec.message() + ")");
  tcp::endpoint endpoint(address, static_cast<unsigned short>(s.options.port));
  s.acceptor.emplace(s.ioc);
  s.acceptor->open(endpoint.protocol(), ec);
  if (!ec) s.acceptor->set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor->bind(endpoint, ec);
  if (!ec) s.acceptor->listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    s.acceptor.reset();
    throw Error("serve", "cannot listen on " + where + ": " + ec.message());
  }
  s.bound_port = s.acceptor->local_endpoint().port();
  s.worker = std::thread([&s] { s.work(); });
  s.accept();
  for (int i = 0; i < s.options.io_threads; ++i) s.io_threads.emplace_back([&s] { s.ioc.run(); });
}

void PolicyServer::stop() {
  Impl& s = *impl_;
  if (!s.acceptor || s.stopped.exchange(true)) return;
  {
    std::lock_guard<std::mutex> lock(s.queue_mutex);
    s.stopping = true;
  }
  s.queue_cv.notify_all();
  if (s.worker.joinable()) s.worker.join();
  s.queue.clear();  // drops the waiting sessions' last references
  s.ioc.stop();
  for (auto& t : s.io_threads) t.join();
  s.io_threads.clear();
  beast::error_code ignored;
  s.acceptor->close(ignored);
}

int PolicyServer::port() const { return impl_->bound_port; }

ServerStats PolicyServer::stats() const {
  const Impl& s = *impl_;
  return ServerStats{s.connections.load(), s.open_connections.load(), s.requests.load(), s.refused.load(),
                     s.rejected.load(), s.dropped.load(), s.health_checks.load()};
}

}  // namespace vtla::serve
