// fusion.concat: Diffusion Policy's global conditioning. Each token group is flattened (fixed-length
// groups: cameras, state) or masked-mean-pooled (variable-length groups: text), and the results are
// concatenated into Context.global [B,C]. The expected group shapes are config, so C is known before
// any data is seen and a composer can check it against the head's global_cond_dim. With an
// observation history of T steps the Policy hands T x the groups, step-major (all groups of the
// oldest step first), and C is T times one step's width: Diffusion Policy's [B, T * features].
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/plugin.hpp"

namespace {

using vtla::Error;
constexpr const char* kType = "fusion.concat";

class ConcatFusion : public vtla::Fusion {
 public:
  explicit ConcatFusion(const vtla::PluginArgs& args) : vtla::Fusion(kType) {
    const vtla::ConfigNode& cfg = args.config;
    widths_ = cfg.at("widths").as_int_list();
    lengths_ = cfg.at("lengths").as_int_list();
    std::vector<std::string> pool = cfg.at("pool").as_string_list();
    history_ = cfg.at("history").as_int();
    const size_t n = widths_.size();
    if (n == 0) throw Error(cfg.at("widths").loc().str(), "widths: at least one group");
    if (lengths_.empty()) lengths_.assign(n, 1);
    if (pool.empty()) pool.assign(n, "flatten");
    if (lengths_.size() != n || pool.size() != n)
      throw Error(cfg.at("widths").loc().str(), "widths has " + std::to_string(n) + " groups but lengths has " +
                                                    std::to_string(lengths_.size()) + " and pool " +
                                                    std::to_string(pool.size()) + " (give one entry per group, or none)");
    for (size_t i = 0; i < n; ++i) {
      if (pool[i] != "flatten" && pool[i] != "mean")
        throw Error(cfg.at("pool").loc().str(), "pool[" + std::to_string(i) + "]: '" + pool[i] + "' is not flatten|mean");
      if (widths_[i] < 1 || lengths_[i] < 1)
        throw Error(cfg.at("widths").loc().str(), "group " + std::to_string(i) + ": widths and lengths must be >= 1");
      mean_.push_back(pool[i] == "mean");
      width_ += mean_[i] ? widths_[i] : widths_[i] * lengths_[i];
    }
    width_ *= history_;
  }

  int64_t width() const override { return width_; }

  vtla::Context fuse(const std::vector<vtla::Tokens>& groups) override {
    const size_t n = widths_.size();
    if (groups.size() != n * static_cast<size_t>(history_)) {
      std::string names;
      for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.source;
      throw Error(kType, "expected " + std::to_string(n) + " token groups" +
                             (history_ > 1 ? " x " + std::to_string(history_) + " observation steps" : std::string()) +
                             ", got " + std::to_string(groups.size()) + " (" + names + ")");
    }
    std::vector<torch::Tensor> parts;
    for (size_t j = 0; j < groups.size(); ++j) {
      const size_t i = j % n;  // the group's place within its step
      const vtla::Tokens& g = groups[j];
      g.check();
      const std::string expected = "[B," + (mean_[i] ? std::string("N") : std::to_string(lengths_[i])) + "," +
                                   std::to_string(widths_[i]) + "]";
      if (g.width() != widths_[i] || (!mean_[i] && g.length() != lengths_[i]) ||
          (!parts.empty() && g.batch() != parts[0].size(0)))
        throw Error(kType, "group " + std::to_string(j) + " ('" + g.source + "'): expected " + expected + ", got " +
                               vtla::shape_string(vtla::shape_of(g.x)));
      torch::Tensor valid = g.valid.defined() ? g.valid.to(g.x.dtype()).unsqueeze(-1) : torch::ones_like(g.x.narrow(2, 0, 1));
      torch::Tensor x = g.x * valid;  // invalid tokens (a missing camera, padding) contribute zeros
      if (mean_[i])
        parts.push_back(x.sum(1) / valid.sum(1).clamp_min(1.0));
      else
        parts.push_back(x.reshape({g.batch(), -1}));
    }
    vtla::Context ctx;
    ctx.global = torch::cat(parts, 1);
    return ctx;
  }

 private:
  std::vector<int64_t> widths_, lengths_;
  std::vector<bool> mean_;
  int64_t history_ = 1;
  int64_t width_ = 0;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("widths", "int_list").required().min(1).doc("token width D of each group, in the order the encoders are listed"),
    vtla::Param("lengths", "int_list").def("[]").min(1)
        .doc("token count N of each flattened group (ignored for mean groups); empty = 1 per group"),
    vtla::Param("pool", "string_list").def("[]")
        .doc("per group: flatten (N*D features, fixed N) or mean (masked mean over tokens, D features); empty = all flatten"),
    vtla::Param("history", "int").def("1").min(1).max(16)
        .doc("observation steps (= policy.observation.history): the groups come once per step, C = steps x one step's width"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Fusion, ConcatFusion>(
        kType, "1.0.0", "DP global conditioning: flatten or masked-mean each token group, concatenate -> Context.global [B,C]",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("concat", kFactories)
