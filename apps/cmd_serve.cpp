// vtla serve CKPT_DIR|CONFIG: a policy behind openpi's WebSocket protocol (docs/deploy.md).
//   vtla serve configs/variants/vla_pi0.yaml --random-init --port 8000 --map libero
//   vtla serve models/vla_pi0_tiny_pick_place_gripper --port 8000 --api-key secret
// Prints one "serving ..." line once it listens (with --port 0, the port it got), a log line per
// connection and refused request, and its counters on SIGINT/SIGTERM.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include <pthread.h>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/serve/policy_service.hpp"

namespace vtla::cli {

void add_serve_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("serve", "Serve a policy over openpi's WebSocket protocol (msgpack-numpy)");
  struct Args {
    PolicyArgs policy{"vtla serve"};
    std::string host = "0.0.0.0", api_key, map;
    int port = 8000, steps = 0, io_threads = 2;
    uint64_t noise_seed = 0;
    double max_message_mb = 64, idle_timeout = 30;
    size_t max_connections = 256;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("policy", a->policy.config, "Checkpoint directory or variant config")->required();
  cmd->add_flag("--random-init", a->policy.random_init, "Compose with fresh weights instead of the init: sources");
  cmd->add_option("--weights", a->policy.weights, "Checkpoint directory whose weights and norm stats to load");
  cmd->add_option("--scale", a->policy.scale, "tiny | paper (swaps the variant's scale file)");
  cmd->add_option("--set", a->policy.sets, "Override a.b.c=value, repeatable");
  cmd->add_option("--seed", a->policy.seed, "Seeds the weights with --random-init and the noise of every request");
  cmd->add_option("--steps", a->steps, "Flow/diffusion steps (default: the head's)");
  cmd->add_option("--threads", a->policy.threads, "LibTorch intra-op and OpenBLAS threads for inference")->check(CLI::Range(1, 256));
  cmd->add_option("--host", a->host, "Address to listen on (default 0.0.0.0)");
  cmd->add_option("--port", a->port, "Port (default 8000; 0 = any free port, printed)")->check(CLI::Range(0, 65535));
  cmd->add_option("--api-key", a->api_key, "Require `Authorization: Api-Key KEY` at the handshake");
  cmd->add_option("--map", a->map, "Key map: libero | aloha | vtla or a YAML file (default: the policy's own key names)");
  cmd->add_option("--max-message-mb", a->max_message_mb, "Largest request in MiB (default 64; 0 = no cap)")->check(CLI::Range(0.0, 4096.0));
  cmd->add_option("--idle-timeout", a->idle_timeout, "Seconds without a frame or pong before a client is dropped (default 30)")
      ->check(CLI::Range(1.0, 86400.0));
  cmd->add_option("--io-threads", a->io_threads, "Network threads (default 2; inference runs on its own thread)")->check(CLI::Range(1, 64));
  cmd->add_option("--max-connections", a->max_connections, "Open connections before new ones get 503 (default 256)");
  cmd->callback([a] {
    // SIGINT/SIGTERM are waited for below; block them before any thread starts so none takes them.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    auto policy = std::make_shared<Policy>(open_policy(a->policy));
    if (a->policy.threads > 0) set_threads(a->policy.threads);
    serve::ServiceOptions so;
    so.seed = a->policy.seed;
    so.steps = a->steps;
    auto service = std::make_shared<serve::PolicyService>(policy, a->map.empty() ? serve::KeyMap::identity()
                                                                                 : serve::KeyMap::load(a->map), so);
    serve::ServerOptions o;
    o.host = a->host;
    o.port = a->port;
    o.api_key = a->api_key;
    o.max_message_bytes = static_cast<size_t>(a->max_message_mb * 1024.0 * 1024.0);
    o.idle_timeout_s = a->idle_timeout;
    o.io_threads = a->io_threads;
    o.max_connections = a->max_connections;
    serve::PolicyServer server(service, o);
    server.start();
    std::printf("serving %s on ws://%s:%d (health: http://%s:%d/healthz), %s, key map %s%s\n",
                policy->composition().name().c_str(), a->host.c_str(), server.port(), a->host.c_str(), server.port(),
                threading_info().summary().c_str(), a->map.empty() ? "(the policy's key names)" : a->map.c_str(),
                a->api_key.empty() ? "" : ", API key required");
    std::fflush(stdout);
    int received = 0;
    sigwait(&signals, &received);
    server.stop();
    const serve::ServerStats s = server.stats();
    std::printf("stopped (%s): %llu connections, %llu requests answered, %llu refused, %llu rejected at the handshake, "
                "%llu dropped, %llu health checks\n",
                received == SIGINT ? "SIGINT" : "SIGTERM", static_cast<unsigned long long>(s.connections),
                static_cast<unsigned long long>(s.requests), static_cast<unsigned long long>(s.refused),
                static_cast<unsigned long long>(s.rejected), static_cast<unsigned long long>(s.dropped),
                static_cast<unsigned long long>(s.health_checks));
  });
}

}  // namespace vtla::cli
