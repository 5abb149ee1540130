#pragma once
// What `vtla serve` serves: a Policy behind the openpi protocol (docs/deploy.md, "Serving").
//   metadata (sent on connect): {"variant", "server", "action_dim", "horizon", "history",
//     "state_dim", "prompt" (the default), "key_map", "normalised" (norm stats loaded),
//     "observation": {client key: {"key": policy key, "dtype", "shape", "doc"}}}
//   request: {client key: ndarray | str, ...}, nested maps flattened with "/" (images/cam_high);
//     one observation, without a batch dim; with a history of T steps each tensor has T first.
//     Images uint8 [H,W,3] or channel-first [3,H,W]; tactile forces float [n_taxels,3] in newtons;
//     state float [S]; prompt str (optional: the config's prompt).
//   reply: {"actions": float32 [H,A] in the robot's units (norm stats undone),
//           "server_timing": {"infer_ms" (the policy alone: predict and unnormalise),
//                             "handle_ms" (decode, checks and infer: all but the reply's encoding),
//                             "prev_total_ms" (from the second request on)}}
// Every request gets the same noise seed (ServiceOptions::seed), so a request reproduces
// `vtla act --seed` on the same observation; openpi instead advances its rng per request.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtla/core/types.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/export.hpp"
#include "vtla/serve/key_map.hpp"
#include "vtla/serve/policy_server.hpp"
#include "vtla/serve/wire.hpp"

namespace vtla::serve {

struct VTLA_API ServiceOptions {
  uint64_t seed = 0;  // noise seed of every request
  int steps = 0;      // flow/diffusion steps; 0 = the head's default
  WireLimits limits;  // msgpack decoding bounds
};

class VTLA_API PolicyService : public RequestHandler {
 public:
  PolicyService(std::shared_ptr<Policy> policy, KeyMap map, ServiceOptions options = {});
  ~PolicyService() override;

  std::string metadata() override;
  std::string handle(const std::string& request, const RequestTiming& timing) override;

  WireValue metadata_value() const;
  // The request as the policy's observation (batch 1). An Error names the client key, what arrived
  // and what was expected; unexpected or missing keys list every expected key with dtype and shape.
  Observation observation(const WireValue& request) const;
  // One observation's chunk in the robot's units, float32 [H,A].
  torch::Tensor infer(const Observation& observation);

 private:
  std::shared_ptr<Policy> policy_;
  KeyMap map_;
  ServiceOptions options_;
  std::vector<ObservationKey> keys_;  // the policy's, read once
  std::string default_prompt_;
};

}  // namespace vtla::serve
