// PolicyServer (Boost.Beast) with a scripted handler: the protocol (health, metadata first, replies
// in order, errors as a text frame + close 1011, the API key, the message cap) and robustness
// (many clients at once, never two inferences at once, slow, silent, half-sent and vanished
// clients do not stall the others).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "vtla/core/error.hpp"
#include "vtla/serve/policy_server.hpp"
#include "ws_client.hpp"

using namespace vtla::serve;
using vtla::test::WsClient;

namespace {

// "bad..." is refused; anything else comes back as "echo:<request>|<prev_total_ms given>".
class ScriptedHandler : public RequestHandler {
 public:
  explicit ScriptedHandler(int delay_ms = 0) : delay_ms_(delay_ms) {}
  std::string metadata() override { return "META"; }
  std::string handle(const std::string& request, const RequestTiming& timing) override {
    const int now = ++in_flight_;
    max_in_flight_ = std::max(max_in_flight_.load(), now);
    {
      std::lock_guard<std::mutex> lock(m_);
      threads_.insert(std::this_thread::get_id());
    }
    if (delay_ms_) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms_));
    --in_flight_;
    ++calls_;
    if (request.rfind("bad", 0) == 0) throw vtla::Error("request", "refused '" + request + "'");
    return "echo:" + request + "|" + (timing.prev_total_ms >= 0 ? "prev" : "first");
  }
  std::atomic<int> in_flight_{0}, max_in_flight_{0}, calls_{0};
  std::mutex m_;
  std::set<std::thread::id> threads_;

 private:
  int delay_ms_;
};

struct Served {
  std::shared_ptr<ScriptedHandler> handler;
  std::unique_ptr<PolicyServer> server;
  std::vector<std::string> log;
  std::mutex log_mutex;
  explicit Served(int delay_ms = 0, ServerOptions o = {}) : handler(std::make_shared<ScriptedHandler>(delay_ms)) {
    o.host = "127.0.0.1";
    o.port = 0;
    o.log = [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(log_mutex);
      log.push_back(line);
    };
    server = std::make_unique<PolicyServer>(handler, o);
    server->start();
  }
  ~Served() { server->stop(); }  // before the log its threads write to goes
  int port() const { return server->port(); }
  bool logged(const std::string& part) {
    std::lock_guard<std::mutex> lock(log_mutex);
    for (const auto& l : log)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
};

template <class F>
bool eventually(F&& f, double seconds = 10) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

}  // namespace

TEST(PolicyServer, HealthAndPlainHttp) {
  Served s;
  EXPECT_EQ(vtla::test::http_get(s.port(), "/healthz"), "200 OK\n");
  EXPECT_EQ(vtla::test::http_get(s.port(), "/").substr(0, 4), "426 ");
  EXPECT_EQ(s.server->stats().health_checks, 1u);
}

TEST(PolicyServer, MetadataFirstThenRepliesInOrder) {
  Served s;
  WsClient c(s.port());
  EXPECT_EQ(c.metadata(), "META");
  EXPECT_EQ(c.request("a").value_or("?"), "echo:a|first");
  EXPECT_EQ(c.request("b").value_or("?"), "echo:b|prev");
  c.close();
  EXPECT_TRUE(eventually([&] { return s.logged("closed after 2 requests"); }));
  EXPECT_EQ(s.server->stats().requests, 2u);
}

TEST(PolicyServer, ARefusedRequestGetsItsMessageThenClose1011AndTheServerGoesOn) {
  Served s;
  WsClient c(s.port());
  EXPECT_FALSE(c.request("bad input").has_value());
  EXPECT_NE(c.text().find("refused 'bad input'"), std::string::npos) << c.text();
  EXPECT_FALSE(c.read_frame().has_value());
  EXPECT_EQ(c.close_code(), 1011);
  EXPECT_TRUE(s.logged("request 1 refused: request: refused 'bad input'"));
  WsClient next(s.port());
  EXPECT_EQ(next.request("x").value_or("?"), "echo:x|first");
  EXPECT_EQ(s.server->stats().refused, 1u);
}

TEST(PolicyServer, TheApiKeyIsCheckedAtTheHandshake) {
  ServerOptions o;
  o.api_key = "secret";
  Served s(0, o);
  EXPECT_THROW(WsClient(s.port()), boost::system::system_error);
  EXPECT_THROW(WsClient(s.port(), "wrong"), boost::system::system_error);
  EXPECT_TRUE(s.logged("refused at handshake: wrong API key"));
  EXPECT_TRUE(s.logged("refused at handshake: no Authorization header"));
  WsClient ok(s.port(), "secret");
  EXPECT_EQ(ok.request("k").value_or("?"), "echo:k|first");
  EXPECT_EQ(s.server->stats().rejected, 2u);
}

TEST(PolicyServer, AMessageOverTheCapIsClosedWith1009) {
  ServerOptions o;
  o.max_message_bytes = 1024;
  Served s(0, o);
  WsClient big(s.port());
  EXPECT_FALSE(big.request(std::string(4096, 'x')).has_value());
  EXPECT_EQ(big.close_code(), 1009);
  EXPECT_TRUE(eventually([&] { return s.logged("over the 1024-byte cap"); }));
  WsClient small(s.port());
  EXPECT_EQ(small.request(std::string(1000, 'y')).value_or("?").substr(0, 6), "echo:y");
}

TEST(PolicyServer, ManyClientsAtOnceAreServedInOrderOneInferenceAtATime) {
  Served s(/*delay_ms=*/1);
  constexpr int kClients = 16, kRequests = 20;
  std::atomic<int> good{0}, wrong{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      WsClient client(s.port());
      for (int r = 0; r < kRequests; ++r) {
        const std::string req = std::to_string(c) + "." + std::to_string(r);
        const auto reply = client.request(req);
        (reply && reply->rfind("echo:" + req + "|", 0) == 0 ? good : wrong)++;
      }
      client.close();
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(good.load(), kClients * kRequests);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(s.handler->max_in_flight_.load(), 1) << "two requests ran inference at once";
  // The inference thread, plus the I/O threads that ran a request finding the queue idle.
  EXPECT_LE(s.handler->threads_.size(), 3u);
}

TEST(PolicyServer, BadClientsMixedWithGoodOnesDoNotCostAGoodRequest) {
  Served s(/*delay_ms=*/1);
  std::atomic<int> answered{0}, refused{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 16; ++c)
    clients.emplace_back([&, c] {
      for (int r = 0; r < 5; ++r) {
        WsClient client(s.port());
        if (c % 2) {
          if (!client.request("bad " + std::to_string(c)).has_value() && !client.text().empty() &&
              !client.read_frame().has_value() && client.close_code() == 1011)
            ++refused;
        } else if (client.request("good").value_or("").rfind("echo:good", 0) == 0) {
          ++answered;
        }
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(answered.load(), 40);
  EXPECT_EQ(refused.load(), 40);
}

TEST(PolicyServer, SilentHalfSentAndVanishedClientsDoNotStallOthers) {
  ServerOptions o;
  o.idle_timeout_s = 1;
  o.handshake_timeout_s = 1;
  Served s(/*delay_ms=*/200, o);
  namespace net = boost::asio;
  net::io_context ioc;
  // Half an HTTP request, then nothing.
  net::ip::tcp::socket half_http(ioc);
  half_http.connect({net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(s.port())});
  net::write(half_http, net::buffer(std::string("GET / HTTP/1.1\r\nHost: x\r\n")));
  // A connected client that never sends nor reads (so it answers no ping either).
  WsClient silent(s.port());
  // A client that sends the header of a 100-byte masked binary frame and 10 bytes of it.
  WsClient half_frame(s.port());
  const unsigned char header[] = {0x82, 0x80 | 100, 1, 2, 3, 4};
  net::write(half_frame.socket(), net::buffer(header, sizeof header));
  net::write(half_frame.socket(), net::buffer(std::string(10, 'z')));
  // A client that sends a request and vanishes while it is being served.
  {
    WsClient vanishing(s.port());
    vanishing.send("gone");
    boost::system::error_code ec;
    vanishing.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
    vanishing.socket().close(ec);
  }
  // Meanwhile a good client is answered after at most the vanished request's 200 ms and its own.
  const auto t0 = std::chrono::steady_clock::now();
  WsClient good(s.port());
  EXPECT_EQ(good.request("ok").value_or("?"), "echo:ok|first");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  // The half frame and the silent client are dropped by the idle timeout (neither answers the
  // keep-alive pings; a client library that reads in the background, as Python's websockets does,
  // answers them and stays), the half HTTP request by the handshake timeout.
  EXPECT_TRUE(eventually([&] { return s.server->stats().dropped >= 2; }));
  EXPECT_TRUE(s.logged("dropped while reading after 0 requests: no frame or pong for"));
  EXPECT_TRUE(eventually([&] { return s.logged("no valid HTTP request"); }));
  EXPECT_FALSE(silent.request("late").has_value());
  WsClient again(s.port());
  EXPECT_EQ(again.request("still").value_or("?"), "echo:still|first");
}

TEST(PolicyServer, StartRefusesAPortInUse) {
  Served s;
  ServerOptions o;
  o.host = "127.0.0.1";
  o.port = s.port();
  PolicyServer second(std::make_shared<ScriptedHandler>(), o);
  try {
    second.start();
    FAIL() << "bound a port in use";
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(s.port())), std::string::npos) << e.what();
  }
}
