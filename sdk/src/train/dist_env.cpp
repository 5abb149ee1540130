// torchrun's environment -> DistributedOptions (dist_env.hpp).
#include "vtla/train/dist_env.hpp"

#include <cerrno>
#include <cstdlib>

#include "vtla/core/error.hpp"

namespace vtla::train {

namespace {

const char* kWhere = "torchrun environment";

// A whole-string decimal integer within [lo, hi], else an Error naming NAME=VALUE.
int parse_int(const std::string& name, const std::string& value, long lo, long hi, const std::string& rule) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || errno != 0 || *end != '\0' || v < lo || v > hi)
    throw Error(kWhere, name + "=" + value + ": " + rule);
  return static_cast<int>(v);
}

}  // namespace

DistributedOptions distributed_from_environment(const GetEnv& getenv) {
  const GetEnv get = getenv ? getenv : [](const std::string& n) -> std::optional<std::string> {
    const char* v = std::getenv(n.c_str());
    return v ? std::optional<std::string>(v) : std::nullopt;
  };
  DistributedOptions d;
  const auto world = get("WORLD_SIZE"), rank = get("RANK");
  if (world) d.world = parse_int("WORLD_SIZE", *world, 1, 65536, "must be a whole number >= 1");
  if (!d.enabled()) {
    // A stray rank without a world is a launch mistake, not a single process.
    if (rank && *rank != "0")
      throw Error(kWhere, "RANK=" + *rank + " is set but WORLD_SIZE is " + (world ? *world : std::string("unset")) +
                              ": a rank needs WORLD_SIZE > 1 (or unset RANK to train alone)");
    return d;
  }
  if (!rank) throw Error(kWhere, "WORLD_SIZE=" + *world + " is set but RANK is not: each process needs its RANK");
  d.rank = parse_int("RANK", *rank, 0, d.world - 1, "must be in [0, " + std::to_string(d.world) + ") for WORLD_SIZE=" + *world);
  const auto addr = get("MASTER_ADDR"), port = get("MASTER_PORT");
  if (!addr || addr->empty()) throw Error(kWhere, "WORLD_SIZE=" + *world + " needs MASTER_ADDR (rank 0's host)");
  if (!port) throw Error(kWhere, "WORLD_SIZE=" + *world + " needs MASTER_PORT (the rendezvous port on rank 0's host)");
  d.master_addr = *addr;
  d.master_port = parse_int("MASTER_PORT", *port, 1, 65535, "must be a port number in [1, 65535]");
  d.local_rank = d.rank;
  if (const auto lr = get("LOCAL_RANK")) d.local_rank = parse_int("LOCAL_RANK", *lr, 0, d.world - 1, "must be in [0, WORLD_SIZE)");
  if (const auto lw = get("LOCAL_WORLD_SIZE")) {
    const int local_world = parse_int("LOCAL_WORLD_SIZE", *lw, 1, d.world, "must be in [1, WORLD_SIZE=" + *world + "]");
    if (d.local_rank >= local_world)
      throw Error(kWhere, "LOCAL_RANK=" + std::to_string(d.local_rank) + " is not below LOCAL_WORLD_SIZE=" + *lw);
  }
  if (const auto agent = get("TORCHELASTIC_USE_AGENT_STORE")) d.agent_store = *agent == "True";
  if (const auto restart = get("TORCHELASTIC_RESTART_COUNT"))
    d.restart_count = parse_int("TORCHELASTIC_RESTART_COUNT", *restart, 0, 1 << 30, "must be a whole number >= 0");
  return d;
}

}  // namespace vtla::train
