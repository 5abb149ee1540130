// What serving costs on top of inference: a tiny OmniVTLA behind `vtla serve`'s server on
// loopback, one client. Each iteration runs the same observation twice, side by side: straight
// through PolicyService::infer (what the server's inference thread runs: Policy::predict and the
// unnormalisation) and as a full request (msgpack-numpy encode, WebSocket round trip, decode,
// key checks, infer, reply). Counters: act_ms, serve_ms and overhead = serve_ms / act_ms - 1
// (issue target: < 0.10 at tiny scale).
#include <benchmark/benchmark.h>

#include <chrono>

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
  double act_ms = 0, serve_ms = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    benchmark::DoNotOptimize(service->infer(obs));
    act_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    t0 = Clock::now();
    auto reply = client.request(request);
    serve_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!reply) state.SkipWithError(("request refused: " + client.text()).c_str());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["act_ms"] = act_ms / n;
  state.counters["serve_ms"] = serve_ms / n;
  state.counters["overhead"] = serve_ms / act_ms - 1.0;
  state.counters["request_kb"] = static_cast<double>(request.size()) / 1024.0;
  state.counters["threads"] = static_cast<double>(vtla::threading_info().intra_op);
}
BENCHMARK(BM_ServeOverhead)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
