// What serving costs on top of inference, for a tiny OmniVTLA behind `vtla serve`'s server on
// loopback with one client:
//   BM_ServeOverhead: each request's round trip against the policy time the server measured for it
//     (server_timing.infer_ms: predict + unnormalise), so both come from the same execution:
//     overhead = (round trip - infer) / infer (issue target: < 0.10 at tiny scale). The rest is
//     msgpack-numpy encode/decode, key and shape checks, the WebSocket round trip and the hand-off
//     to the inference thread.
//   BM_HandleOverhead: PolicyService::handle against infer alone, in process (the codec's part).
//   BM_TransportRoundTrip / BM_LoopbackFloor: the transport alone, and a plain TCP echo under it.
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "build_registry.hpp"
#include "serve_requests.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/serve/policy_service.hpp"
#include "ws_client.hpp"

namespace {

using Clock = std::chrono::steady_clock;

void BM_ServeOverhead(benchmark::State& state) {
  vtla::set_threads(static_cast<int>(state.range(0)));
  vtla::PolicyOptions o;
  o.random_init = true;
  auto policy = std::make_shared<vtla::Policy>(vtla::Policy::from_config(
      std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + "omnivtla.yaml", vtla::test::registry(), o));
  auto service = std::make_shared<vtla::serve::PolicyService>(policy, vtla::serve::KeyMap::identity());
  vtla::serve::ServerOptions so;
  so.host = "127.0.0.1";
  so.port = 0;
  so.log = [](const std::string&) {};
  vtla::serve::PolicyServer server(service, so);
  server.start();
  vtla::test::WsClient client(server.port());
  const vtla::Observation obs = policy->example_observation(1, 0);
  const std::string request = vtla::serve::encode_msgpack(vtla::test::request_of(obs));
  for (int i = 0; i < 3; ++i) {  // warm-up
    service->infer(obs);
    client.request(request);
  }
  double infer_ms = 0, serve_ms = 0, handle_ms = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto reply = client.request(request);
    serve_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!reply) {
      state.SkipWithError(("request refused: " + client.text()).c_str());
      break;
    }
    const auto v = vtla::serve::decode_msgpack(reply->data(), reply->size());
    infer_ms += v.find("server_timing")->find("infer_ms")->real;
    handle_ms += v.find("server_timing")->find("handle_ms")->real;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["infer_ms"] = infer_ms / n;
  state.counters["handle_ms"] = handle_ms / n;
  state.counters["serve_ms"] = serve_ms / n;
  state.counters["overhead"] = serve_ms / infer_ms - 1.0;
  state.counters["request_kb"] = static_cast<double>(request.size()) / 1024.0;
  state.counters["threads"] = static_cast<double>(vtla::threading_info().intra_op);
}
BENCHMARK(BM_ServeOverhead)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

// The in-process part of the overhead: PolicyService::handle (msgpack decode, key and shape
// checks, infer, reply encode) against infer alone, no network, no thread hand-off.
void BM_HandleOverhead(benchmark::State& state) {
  vtla::set_threads(1);
  vtla::PolicyOptions o;
  o.random_init = true;
  auto policy = std::make_shared<vtla::Policy>(vtla::Policy::from_config(
      std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + "omnivtla.yaml", vtla::test::registry(), o));
  vtla::serve::PolicyService service(policy, vtla::serve::KeyMap::identity());
  const vtla::Observation obs = policy->example_observation(1, 0);
  const std::string request = vtla::serve::encode_msgpack(vtla::test::request_of(obs));
  for (int i = 0; i < 3; ++i) service.handle(request, {});
  double act_ms = 0, handle_ms = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    benchmark::DoNotOptimize(service.infer(obs));
    act_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    t0 = Clock::now();
    benchmark::DoNotOptimize(service.handle(request, {}));
    handle_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["act_ms"] = act_ms / n;
  state.counters["handle_ms"] = handle_ms / n;
  state.counters["overhead"] = handle_ms / act_ms - 1.0;
}
BENCHMARK(BM_HandleOverhead)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

// The transport alone: the same 25 KB request to a handler that answers a fixed 400-byte reply at
// once (WebSocket framing, loopback, the hand-off to the inference thread and back).
class FixedReply : public vtla::serve::RequestHandler {
 public:
  std::string metadata() override { return "meta"; }
  std::string handle(const std::string&, const vtla::serve::RequestTiming&) override { return std::string(400, 'r'); }
};

void BM_TransportRoundTrip(benchmark::State& state) {
  vtla::serve::ServerOptions so;
  so.host = "127.0.0.1";
  so.port = 0;
  so.log = [](const std::string&) {};
  vtla::serve::PolicyServer server(std::make_shared<FixedReply>(), so);
  server.start();
  vtla::test::WsClient client(server.port());
  const std::string request(26195, 'q');
  for (auto _ : state) benchmark::DoNotOptimize(client.request(request));
}
BENCHMARK(BM_TransportRoundTrip)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

// The floor under it: the same bytes over a plain loopback TCP socket to an echo thread (no
// WebSocket, no server), what this machine's loopback and thread wake-ups cost by themselves.
void BM_LoopbackFloor(benchmark::State& state) {
  namespace net = boost::asio;
  using tcp = net::ip::tcp;
  net::io_context ioc;
  tcp::acceptor acceptor(ioc, tcp::endpoint(net::ip::make_address("127.0.0.1"), 0));
  const size_t in = 26195, out = 400;
  std::thread echo([&] {
    tcp::socket peer = acceptor.accept();
    peer.set_option(tcp::no_delay(true));
    std::string buf(in, '\0'), reply(out, 'r');
    boost::system::error_code ec;
    while (net::read(peer, net::buffer(buf), ec) == in && !ec) net::write(peer, net::buffer(reply), ec);
  });
  tcp::socket client(ioc);
  client.connect(acceptor.local_endpoint());
  client.set_option(tcp::no_delay(true));
  const std::string request(in, 'q');
  std::string reply(out, '\0');
  for (auto _ : state) {
    net::write(client, net::buffer(request));
    net::read(client, net::buffer(reply));
  }
  client.close();
  echo.join();
}
BENCHMARK(BM_LoopbackFloor)->Unit(benchmark::kMicrosecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
