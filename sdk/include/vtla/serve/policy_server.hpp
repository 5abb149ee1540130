#pragma once
// The network side of `vtla serve`: an HTTP/WebSocket server (Boost.Beast) speaking openpi's
// policy-server protocol (docs/deploy.md, "Serving"):
//   - GET /healthz answers 200 "OK\n"; any other plain HTTP request 426 Upgrade Required;
//   - a WebSocket upgrade (optionally checked for `Authorization: Api-Key <key>`, else 401) gets
//     the handler's metadata as its first binary frame, then every binary frame is one request and
//     gets one binary reply, in order;
//   - a request the handler refuses gets the message as a text frame, then a close with code 1011
//     (as openpi sends its traceback), and one log line; the other connections go on.
// No compression; a message cap (1009 "message too big" above it); keep-alive pings with an idle
// timeout drop dead clients. Networking runs on `io_threads` threads. Requests from all connections
// go through one FIFO queue to one inference thread, and the handler never runs twice at once: a
// request that finds the queue empty and that thread idle is run by the I/O thread that read it
// (two thread hand-offs fewer; only with 2+ I/O threads, so another one keeps serving the network).
// A connection sends its next request only after its reply, so each connection is served in order.
// No Boost in this header.
//
//   auto server = vtla::serve::PolicyServer(handler, {.port = 8000});
//   server.start();          // binds (port 0: an ephemeral port, see port()) and serves
//   ...                      // server.stop() from any thread, or the destructor
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "vtla/export.hpp"

namespace vtla::serve {

struct VTLA_API RequestTiming {
  // openpi's prev_total_ms: the previous request's whole turn on this connection, from starting
  // to wait for it to finishing sending its reply; < 0 on a connection's first request.
  double prev_total_ms = -1;
};

// What the server serves. metadata() is called once, by start(); handle() never twice at once
// (from the inference thread, or an I/O thread when the queue is idle).
class VTLA_API RequestHandler {
 public:
  virtual ~RequestHandler();
  virtual std::string metadata() = 0;  // sent on connect (msgpack)
  // One request in, one reply out (msgpack); a vtla::Error (or any std::exception) refuses it.
  virtual std::string handle(const std::string& request, const RequestTiming& timing) = 0;
};

struct VTLA_API ServerOptions {
  std::string host = "0.0.0.0";
  int port = 8000;                            // 0 = any free port
  std::string api_key;                        // "" = no check
  size_t max_message_bytes = size_t{64} << 20;  // per request; 0 = no cap
  double handshake_timeout_s = 10;            // HTTP request + WebSocket handshake
  double idle_timeout_s = 30;                 // no frame (pongs included) for this long: dropped
  int io_threads = 2;
  size_t max_connections = 256;               // more get 503 at the HTTP stage
  // One line per event (connections, refused requests, timeouts); default: stderr, time-stamped.
  std::function<void(const std::string&)> log;
};

struct VTLA_API ServerStats {
  uint64_t connections = 0;       // accepted WebSocket connections, in total
  uint64_t open_connections = 0;
  uint64_t requests = 0;          // answered with a reply
  uint64_t refused = 0;           // answered with an error frame + close 1011
  uint64_t rejected = 0;          // refused at the HTTP stage (key, cap, not a WebSocket)
  uint64_t dropped = 0;           // connections lost to a timeout, an oversized or broken frame
  uint64_t health_checks = 0;
};

class VTLA_API PolicyServer {
 public:
  PolicyServer(std::shared_ptr<RequestHandler> handler, ServerOptions options);
  ~PolicyServer();  // stop()
  PolicyServer(const PolicyServer&) = delete;
  PolicyServer& operator=(const PolicyServer&) = delete;

  void start();      // an Error naming host:port when it cannot bind
  void stop();       // closes the listener and every connection; idempotent
  int port() const;  // the bound port
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::serve
