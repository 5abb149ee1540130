// encoder.text: pi0's language tokens. The observation's prompts go through PromptTokenizer
// (SentencePiece, loaded at the first encode so meta-device counting never needs the file), then an
// embedding table whose output is scaled by sqrt(width), as Gemma's embedder does.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "prompt_tokenizer.hpp"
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
    // Scratch init: std 1/sqrt(width), so the sqrt(width)-scaled embeddings have unit RMS.
    embed_ = register_module("embed_tokens", std::make_shared<vtla::nn::Embedding>(
                                                 pf, vocab_size_, width_, vtla::nn::Init::normal(1.0 / std::sqrt(width_))));
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
    if (cfg.at("freeze").as_bool()) vtla::nn::freeze(*this);
  }

  std::vector<std::string> input_keys() const override { return {"prompt"}; }
  int64_t output_width() const override { return width_; }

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
    out.x = embed_->forward(id_t) * std::sqrt(static_cast<double>(width_));
    out.valid = torch::tensor(std::vector<int64_t>(mask.begin(), mask.end()), torch::kLong)
                    .reshape({batch, max_length_}).to(device, torch::kBool);
    out.ar = torch::zeros({max_length_}, torch::TensorOptions().dtype(torch::kLong).device(device));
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
  std::shared_ptr<vtla::nn::Embedding> embed_;
  std::unique_ptr<vtla::text::PromptTokenizer> tokenizer_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("tokenizer", "path").def("tokenizers/tiny.model")
        .doc("SentencePiece .model; relative to the config file, then the config dirs; read at the first encode"),
    vtla::Param("vocab_size", "int").def("512").min(1)
        .doc("embedding rows; must be >= the tokenizer's piece count (PaliGemma: 257152)"),
    vtla::Param("width", "int").def("64").min(1).doc("token width; embeddings are multiplied by sqrt(width)"),
    vtla::Param("max_length", "int").def("48").min(2).doc("tokens per prompt: truncated or 0-padded with a mask"),
    vtla::Param("freeze", "bool").def("false").doc("stop gradients to the embedding table"),
    vtla::Param("init", "path").def("scratch").doc("scratch, or a safetensors file with embed_tokens.weight"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TextEncoder>(
        kType, "1.0.0", "pi0 prompt tokens: SentencePiece (clean, BOS, \\n, pad+mask) + embedding x sqrt(width)", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("text", kFactories)
