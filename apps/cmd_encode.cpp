// vtla encode ENCODER_YAML --weights FILE --input FILE --out FILE: one encoder on one tensor.
// The tensor named `input` is placed under the encoder's first observation key; `output` is the
// token tensor [B,N,D] and `valid` its mask.
#include <iostream>

#include <torch/torch.h>

#include "commands.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/threading.hpp"

namespace vtla::cli {

void add_encode_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("encode", "Run one encoder on a tensor named `input`; write `output`");
  struct Args {
    std::string config, weights, input, out, prompt;
    std::vector<std::string> sets;
    bool random_init = false;
    uint64_t seed = 0;
    int threads = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("config", a->config, "Encoder block YAML (type: encoder.vit ...)")->required();
  cmd->add_option("--weights", a->weights, "safetensors with the encoder's weights (own, HF or torchvision names)");
  cmd->add_option("--input", a->input, "safetensors holding `input`")->required();
  cmd->add_option("--out", a->out, "output safetensors (`output`, `valid`)")->required();
  cmd->add_option("--prompt", a->prompt, "prompt for text encoders");
  cmd->add_option("--set", a->sets, "Override a.b.c=value, repeatable");
  cmd->add_option("--seed", a->seed, "Seed of --random-init");
  cmd->add_flag("--random-init", a->random_init, "Fresh weights instead of --weights");
  cmd->add_option("--threads", a->threads, "LibTorch intra-op and OpenBLAS threads (default 1)")->check(CLI::Range(1, 256));
  cmd->callback([a] {
    set_threads(a->threads);
    if (a->weights.empty() && !a->random_init) throw Error("encode", "--weights FILE or --random-init is required");
    ConfigNode block = load_config(a->config, a->sets);
    block.erase("init");
    block.erase("weight_map");
    BuildOptions build;
    build.seed = a->seed;
    auto enc = default_registry().create_encoder(block, build);
    if (!a->weights.empty()) {
      try {
        enc->load_weights(load_tensors(a->weights), /*strict=*/true);
      } catch (const Error& e) {
        throw e.with_context(a->weights);
      }
    }
    TensorMap in = load_tensors(a->input);
    if (!in.count("input")) throw Error(a->input, "has no tensor named 'input'");
    const auto keys = enc->input_keys();
    if (keys.empty()) throw Error(a->config, "the encoder reads no observation keys");
    Observation obs;
    const torch::Tensor& x = in.at("input");
    const std::string& key = keys.front();
    if (key.rfind("images/", 0) == 0) obs.images[key] = x;
    else if (key.rfind("tactile/", 0) == 0) obs.tactile[key] = x;
    else if (key == "state") obs.state = x;
    if (key == "prompt" || !a->prompt.empty()) obs.prompt.assign(static_cast<size_t>(x.dim() ? x.size(0) : 1), a->prompt);
    enc->eval();
    torch::NoGradGuard no_grad;
    Tokens t = enc->encode(obs);
    save_tensors(a->out, {{"output", t.x.contiguous()}, {"valid", t.valid.contiguous()}}, {{"source", t.source}});
    std::cout << "wrote " << a->out << ": output " << shape_string(shape_of(t.x)) << " from " << key << "\n";
  });
}

}  // namespace vtla::cli
