// fusion.concat: Diffusion Policy's global conditioning. Each token group is flattened (fixed-length
// groups: cameras, state) or masked-mean-pooled (variable-length groups: text), and the results are
// concatenated into Context.global [B,C]. The expected group shapes are config, so C is known before
// any data is seen and a composer can check it against the head's global_cond_dim.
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
  }

  int64_t width() const override { return width_; }

  vtla::Context fuse(const std::vector<vtla::Tokens>& groups) override {
    if (groups.size() != widths_.size()) {
      std::string names;
      for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.source;
      throw Error(kType, "expected " + std::to_string(widths_.size()) + " token groups, got " +
                             std::to_string(groups.size()) + " (" + names + ")");
    }
    std::vector<torch::Tensor> parts;
    for (size_t i = 0; i < groups.size(); ++i) {
      const vtla::Tokens& g = groups[i];
      g.check();
      const std::string expected = "[B," + (mean_[i] ? std::string("N") : std::to_string(lengths_[i])) + "," +
                                   std::to_string(widths_[i]) + "]";
      if (g.width() != widths_[i] || (!mean_[i] && g.length() != lengths_[i]) ||
          (!parts.empty() && g.batch() != parts[0].size(0)))
        throw Error(kType, "group " + std::to_string(i) + " ('" + g.source + "'): expected " + expected + ", got " +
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
  int64_t width_ = 0;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("widths", "int_list").required().min(1).doc("token width D of each group, in the order the encoders are listed"),
    vtla::Param("lengths", "int_list").def("[]").min(1)
        .doc("token count N of each flattened group (ignored for mean groups); empty = 1 per group"),
    vtla::Param("pool", "string_list").def("[]")
        .doc("per group: flatten (N*D features, fixed N) or mean (masked mean over tokens, D features); empty = all flatten"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Fusion, ConcatFusion>(
        kType, "1.0.0", "DP global conditioning: flatten or masked-mean each token group, concatenate -> Context.global [B,C]",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("concat", kFactories)
