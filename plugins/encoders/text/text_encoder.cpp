// encoder.text: pi0's language tokens. The observation's prompts go through PromptTokenizer
// (SentencePiece, loaded at the first encode so meta-device counting never needs the file), then an
// embedding table whose output is scaled by sqrt(width), as Gemma's embedder does. With `depth` > 0
// it is instead a contrastive text tower (text_tower.hpp): CLIP's unscaled embeddings plus learned
// positions through transformer blocks, pooled.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "prompt_tokenizer.hpp"
#include "text_tower.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/init_weights.hpp"
#include "vtla/nn/layers.hpp"

namespace {

using vtla::Error;
constexpr const char* kType = "encoder.text";

class TextEncoder : public vtla::Encoder {
 public:
  explicit TextEncoder(const vtla::PluginArgs& args)
      : vtla::Encoder(kType), tokenizer_node_(args.config.at("tokenizer")), options_(args.build.tensor_options) {
    const vtla::ConfigNode& cfg = args.config;
    vocab_size_ = cfg.at("vocab_size").as_int();
    width_ = cfg.at("width").as_int();
    max_length_ = cfg.at("max_length").as_int();
    vtla::nn::ParamFactory pf(args.build);
    const int64_t depth = cfg.at("depth").as_int();
    pooling_ = cfg.at("pooling").as_string();
    // Scratch init: std 1/sqrt(width), so the sqrt(width)-scaled embeddings have unit RMS; the
    // tower's unscaled embeddings start as CLIP's (std 0.02).
    const double embed_std = depth > 0 ? 0.02 : 1.0 / std::sqrt(width_);
    embed_ = register_module("embed_tokens", std::make_shared<vtla::nn::Embedding>(
                                                 pf, vocab_size_, width_, vtla::nn::Init::normal(embed_std)));
    if (depth > 0) {
      vtla::text::TextTowerConfig t;
      t.width = width_;
      t.max_length = max_length_;
      t.depth = depth;
      t.heads = cfg.at("heads").as_int();
      t.mlp_dim = cfg.at("mlp_dim").as_int();
      t.projection = cfg.at("projection").as_int();
      t.causal = cfg.at("causal").as_bool();
      t.pooling = pooling_;
      t.activation = cfg.at("activation").as_string();
      if (width_ % t.heads != 0)
        throw Error(cfg.at("heads").loc().str() + ": " + kType + ": 'heads': " + std::to_string(t.heads) +
                    " does not divide width " + std::to_string(width_));
      tower_ = std::make_shared<vtla::text::TextTower>(pf, t);
      tower_->register_into(*this);
    } else if (pooling_ != "tokens" || cfg.at("projection").as_int() > 0) {
      throw Error(cfg.at("pooling").loc().str() + ": " + kType +
                  ": 'pooling' other than tokens and 'projection' need the text tower (depth > 0)");
    }
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
    if (cfg.at("freeze").as_bool()) vtla::nn::freeze(*this);
  }

  std::vector<std::string> input_keys() const override { return {"prompt"}; }
  int64_t output_width() const override { return tower_ ? tower_->out_width() : width_; }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    const auto& prompts = obs.prompt;
    if (prompts.empty()) throw Error(kType, "observation has no 'prompt' (one string per batch element)");
    int64_t batch = 0;
    try {
      batch = obs.batch_size();
    } catch (const Error& e) {
      throw e.with_context(kType);
    }
    if (batch != static_cast<int64_t>(prompts.size()))
      throw Error(kType, "observation 'prompt' has " + std::to_string(prompts.size()) + " strings for batch " +
                             std::to_string(batch));
    const vtla::text::PromptTokenizer& tok = tokenizer();
    std::vector<int64_t> ids;
    std::vector<uint8_t> mask;
    for (const auto& p : prompts) {
      const vtla::text::EncodedPrompt e = tok.encode(p, static_cast<int>(max_length_));
      ids.insert(ids.end(), e.ids.begin(), e.ids.end());
      mask.insert(mask.end(), e.mask.begin(), e.mask.end());
    }
    const auto device = embed_->weight.device();
    torch::Tensor id_t = torch::tensor(ids, torch::kLong).reshape({batch, max_length_}).to(device);
    vtla::Tokens out;
    out.valid = torch::tensor(std::vector<int64_t>(mask.begin(), mask.end()), torch::kLong)
                    .reshape({batch, max_length_}).to(device, torch::kBool);
    if (tower_) {
      out.x = tower_->forward(embed_->forward(id_t), out.valid);
      if (out.x.size(1) == 1) out.valid = torch::ones({batch, 1}, out.valid.options());  // pooled
    } else {
      out.x = embed_->forward(id_t) * std::sqrt(static_cast<double>(width_));
    }
    out.ar = torch::zeros({out.x.size(1)}, torch::TensorOptions().dtype(torch::kLong).device(device));
    out.source = kType;
    return out;
  }

 private:
  // Resolves and loads the tokenizer once; checks that its pieces fit the embedding table.
  const vtla::text::PromptTokenizer& tokenizer() {
    if (!tokenizer_) {
      std::string path;
      try {
        path = vtla::resolve_config_path(tokenizer_node_, vtla::default_config_dirs());
      } catch (const Error& e) {
        throw e.with_context(std::string(kType) + ": tokenizer file");
      }
      auto tok = std::make_unique<vtla::text::PromptTokenizer>(path);
      if (tok->piece_count() > vocab_size_)
        throw Error(std::string(kType) + " (" + tokenizer_node_.loc().str() + ")",
                    "tokenizer " + path + " has " + std::to_string(tok->piece_count()) +
                        " pieces but vocab_size is " + std::to_string(vocab_size_) + " (vocab_size must be >= the piece count)");
      tokenizer_ = std::move(tok);
    }
    return *tokenizer_;
  }

  vtla::ConfigNode tokenizer_node_;
  torch::TensorOptions options_;
  int64_t vocab_size_ = 0, width_ = 0, max_length_ = 0;
  std::string pooling_;
  std::shared_ptr<vtla::nn::Embedding> embed_;
  std::shared_ptr<vtla::text::TextTower> tower_;
  std::unique_ptr<vtla::text::PromptTokenizer> tokenizer_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("tokenizer", "path").def("tokenizers/tiny.model")
        .doc("SentencePiece .model; relative to the config file, then the config dirs; read at the first encode"),
    vtla::Param("vocab_size", "int").def("512").min(1)
        .doc("embedding rows; must be >= the tokenizer's piece count (PaliGemma: 257152)"),
    vtla::Param("width", "int").def("64").min(1).doc("token width; embeddings are multiplied by sqrt(width)"),
    vtla::Param("max_length", "int").def("48").min(2).doc("tokens per prompt: truncated or 0-padded with a mask"),
    vtla::Param("depth", "int").def("0").min(0)
        .doc("0: pi0's embedding tokens; > 0: a contrastive text tower of this many transformer blocks (CLIP/SigLIP)"),
    vtla::Param("heads", "int").def("2").min(1).doc("tower: attention heads (must divide width)"),
    vtla::Param("mlp_dim", "int").def("0").min(0).doc("tower: MLP hidden width; 0 = 4 * width"),
    vtla::Param("causal", "bool").def("true").doc("tower: causal attention (CLIP); false = bidirectional (SigLIP)"),
    vtla::Param("pooling", "choice").choices("tokens|eot|last").def("tokens")
        .doc("tower: tokens = every position; eot = the last real token (CLIP); last = the final padded position (SigLIP)"),
    vtla::Param("activation", "choice").choices("quick_gelu|gelu|gelu_tanh").def("quick_gelu")
        .doc("tower: MLP activation (CLIP quick_gelu, SigLIP gelu_tanh)"),
    vtla::Param("projection", "int").def("0").min(0).doc("tower: output width of a final linear without bias; 0 = none"),
    vtla::Param("freeze", "bool").def("false").doc("stop gradients to every parameter"),
    vtla::Param("init", "path").def("scratch")
        .doc("scratch, or a safetensors file with embed_tokens.weight (and the tower's tensors when depth > 0)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TextEncoder>(
        kType, "1.1.0", "pi0 prompt tokens: SentencePiece (clean, BOS, \\n, pad+mask) + embedding x sqrt(width); with depth > 0 a CLIP/SigLIP text tower", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("text", kFactories)
