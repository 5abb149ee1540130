// encoder.dual: runs its child encoders (created through the host, each with a seed of its own) on
// the same observation and concatenates their token sequences in list order. The children's
// parameters appear as encoders.<i>.*; load_weights hands each child its prefix's tensors.
#include <algorithm>
#include <cctype>
#include <memory>

#include <torch/nn/modules/container/modulelist.h>
#include <torch/torch.h>

#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/param_factory.hpp"

namespace {

class DualEncoder : public vtla::Encoder {
 public:
  explicit DualEncoder(const vtla::PluginArgs& args) : vtla::Encoder("encoder.dual") {
    const vtla::ConfigNode& list = args.config.at("encoders");
    if (list.size() < 2)
      throw vtla::Error(list.loc().str() + ": encoder.dual: 'encoders' needs at least two blocks, got " +
                        std::to_string(list.size()));
    if (!args.host) throw vtla::Error("encoder.dual: created without a plugin host (cannot create children)");
    vtla::nn::ParamFactory seeds(args.build);
    auto modules = register_module("encoders", torch::nn::ModuleList());
    for (size_t i = 0; i < list.size(); ++i) {
      children_.push_back(args.host->create_encoder(list[i], seeds.child_build(i)));
      modules->push_back(children_.back());
      for (const auto& key : children_.back()->input_keys())
        if (std::find(keys_.begin(), keys_.end(), key) == keys_.end()) keys_.push_back(key);
    }
    // Every child sees the one observation, so children that share a tactile key must read it in
    // one form (an image encoder and a raw-force encoder on one group: list them as two policy encoders).
    for (const auto& key : keys_)
      for (size_t i = 0; i < children_.size(); ++i)
        for (size_t j = i + 1; j < children_.size(); ++j)
          if (reads(*children_[i], key) && reads(*children_[j], key) &&
              children_[i]->tactile_form(key) != children_[j]->tactile_form(key))
            throw vtla::Error(list[j].loc().str() + ": encoder.dual: encoders." + std::to_string(j) + " (" +
                              list[j].at("type").as_string() + ") reads '" + key + "' as " +
                              vtla::tactile_form_name(children_[j]->tactile_form(key)) + " but encoders." +
                              std::to_string(i) + " (" + list[i].at("type").as_string() + ") reads it as " +
                              vtla::tactile_form_name(children_[i]->tactile_form(key)) +
                              "; children share one observation, so list them as separate policy encoders");
    for (size_t i = 1; i < children_.size(); ++i)
      if (children_[i]->output_width() != children_[0]->output_width())
        throw vtla::Error(list[i].loc().str() + ": encoder.dual: encoders." + std::to_string(i) + " (" +
                          list[i].at("type").as_string() + ") has output width " +
                          std::to_string(children_[i]->output_width()) + " but encoders.0 (" +
                          list[0].at("type").as_string() + ") has " + std::to_string(children_[0]->output_width()) +
                          "; their tokens are concatenated, so the widths must match (set projection:)");
  }

  std::vector<std::string> input_keys() const override { return keys_; }
  int64_t output_width() const override { return children_[0]->output_width(); }
  // The form of the children that read `key` (they agree: checked at construction).
  vtla::TactileForm tactile_form(const std::string& key) const override {
    for (const auto& child : children_)
      if (reads(*child, key)) return child->tactile_form(key);
    return vtla::TactileForm::Image;
  }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    std::vector<torch::Tensor> x, valid, ar;
    std::string source;
    for (auto& child : children_) {
      vtla::Tokens t = child->encode(obs);
      t.check();
      if (!x.empty() && t.batch() != x[0].size(0))
        throw vtla::Error("encoder.dual", "child '" + t.source + "' gave batch " + std::to_string(t.batch()) +
                                              ", the first child " + std::to_string(x[0].size(0)));
      x.push_back(t.x);
      valid.push_back(t.valid);
      ar.push_back(t.ar);
      source += (source.empty() ? "" : " + ") + t.source;
    }
    vtla::Tokens out;
    out.x = torch::cat(x, 1);
    out.valid = torch::cat(valid, 1);
    out.ar = torch::cat(ar, 0);
    out.source = "encoder.dual[" + source + "]";
    return out;
  }

  // "encoders.<i>.<name>" goes to child i as "<name>" (which may be in any layout that child
  // accepts); a name without such a prefix is unexpected.
  vtla::LoadReport load_weights(const vtla::TensorMap& tensors, bool strict) override {
    std::vector<vtla::TensorMap> parts(children_.size());
    vtla::LoadReport report;
    for (const auto& [name, t] : tensors) {
      size_t i = 0, end = 0;
      const std::string prefix = "encoders.";
      if (name.rfind(prefix, 0) == 0 && (end = name.find('.', prefix.size())) != std::string::npos) {
        const std::string index = name.substr(prefix.size(), end - prefix.size());
        if (!index.empty() && std::all_of(index.begin(), index.end(), ::isdigit) &&
            (i = std::stoul(index)) < children_.size()) {
          parts[i].emplace(name.substr(end + 1), t);
          continue;
        }
      }
      report.unexpected.push_back(name);
    }
    if (strict && !report.unexpected.empty())
      throw vtla::Error("encoder.dual load_weights (strict)",
                        "unexpected '" + report.unexpected.front() + "' (expected names encoders.<0.." +
                            std::to_string(children_.size() - 1) + ">.*)" +
                            (report.unexpected.size() > 1 ? " and " + std::to_string(report.unexpected.size() - 1) + " more" : ""));
    for (size_t i = 0; i < children_.size(); ++i) {
      const std::string p = "encoders." + std::to_string(i) + ".";
      vtla::LoadReport r;
      try {
        r = children_[i]->load_weights(parts[i], strict);
      } catch (const vtla::Error& e) {
        throw e.with_context("encoder.dual: encoders." + std::to_string(i));
      }
      for (const auto& n : r.loaded) report.loaded.push_back(p + n);
      for (const auto& n : r.missing) report.missing.push_back(p + n);
      for (const auto& n : r.unexpected) report.unexpected.push_back(p + n);
    }
    return report;
  }

 private:
  static bool reads(const vtla::Encoder& e, const std::string& key) {
    const auto keys = e.input_keys();
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  }

  std::vector<std::shared_ptr<vtla::Encoder>> children_;
  std::vector<std::string> keys_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("encoders", "component_list").required()
        .doc("the child encoder blocks (each with its own type:), run on the same observation; their tokens are "
             "concatenated in this order and their output widths must match"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, DualEncoder>(
        "encoder.dual", "1.0.0", "two (or more) encoders on one observation, token sequences concatenated", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("dual", kFactories)
