// The vision-language stage (vision_language.hpp).
#include "vtla/pretrain/vision_language.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>

#include "pretrain/stage_util.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/data/vl_corpus.hpp"
#include "vtla/train/contrastive.hpp"
#include "vtla/train/process_group.hpp"

namespace fs = std::filesystem;

namespace vtla::pretrain {

namespace {

// The images of `idx` as uint8 [B,S,S,3] under the vision tower's input key, with one caption each.
Observation corpus_batch(const VlCorpus& c, const std::vector<int64_t>& idx, const std::string& key,
                         const std::vector<std::string>& captions) {
  const int64_t S = c.image_size, row = S * S * 3;
  torch::Tensor images = torch::empty({static_cast<int64_t>(idx.size()), S, S, 3}, torch::kByte);
  for (size_t i = 0; i < idx.size(); ++i)
    std::memcpy(images.data_ptr<uint8_t>() + static_cast<int64_t>(i) * row, c.images.row(idx[i]), static_cast<size_t>(row));
  Observation obs;
  obs.images[key] = images;
  obs.prompt = captions;
  return obs;
}

}  // namespace

VisionLanguageResult pretrain_vision(const StageOptions& options, const std::string& arch, PluginRegistry& registry,
                                     const StageProgressFn& progress) {
  if (arch != "siglip" && arch != "clip") throw Error("vtla pretrain vision", "--arch must be siglip or clip, got '" + arch + "'");
  if (options.data.size() != 1) throw Error("vtla pretrain vision", "needs one --data corpus folder (vtla datagen vl-corpus)");
  const auto t_start = std::chrono::steady_clock::now();
  StageRun run(options, "vision_" + arch, {"retrieval_image_to_text", "retrieval_text_to_image", "logit_scale"}, progress);
  const train::TrainRecipe& recipe = run.recipe();
  const std::string objective = run.block("objective").as_string();
  if (objective != arch)
    throw Error(options.config, "pretrain.objective is '" + objective + "' but --arch is " + arch);

  auto vision = registry.create_encoder(run.block("vision"), stage_build(options.seed, 0));
  auto text = registry.create_encoder(run.block("text"), stage_build(options.seed, 1));
  if (vision->input_keys().size() != 1)
    throw Error(options.config, "pretrain.vision must read one image key, reads " + std::to_string(vision->input_keys().size()));
  if (vision->output_width() != text->output_width())
    throw Error(options.config, "pretrain.vision gives " + std::to_string(vision->output_width()) +
                                    "-wide features but pretrain.text gives " + std::to_string(text->output_width()) +
                                    " (set their projection to the same width)");
  const int64_t image_size = run.block("vision").at("image_size").as_int();
  const VlCorpus corpus = read_vl_corpus(options.data[0], image_size);
  std::vector<int64_t> train_idx, held_idx;
  for (int64_t i = 0; i < corpus.size(); ++i) (corpus.held_out[i] ? held_idx : train_idx).push_back(i);
  if (static_cast<int64_t>(train_idx.size()) < recipe.batch)
    throw Error(options.data[0], "has " + std::to_string(train_idx.size()) + " training images, fewer than the batch " +
                                     std::to_string(recipe.batch));
  if (held_idx.empty()) throw Error(options.data[0], "has no held-out images (zero-shot retrieval needs them)");

  VisionLanguageResult result;
  {
    std::vector<std::string> all;
    for (const auto& caps : corpus.captions) all.insert(all.end(), caps.begin(), caps.end());
    result.captions = static_cast<int64_t>(all.size());
    result.truncated_captions = count_truncated(registry, run.block("text"), all);
  }

  // Temperatures: SigLIP t' and b; CLIP's logit scale.
  torch::Tensor scale = torch::full({}, arch == "siglip" ? train::kSiglipTemperatureInit : train::kClipLogitScaleInit, torch::kFloat);
  torch::Tensor bias = torch::full({}, train::kSiglipBiasInit, torch::kFloat);
  run.add_module("vision", vision, true);
  run.add_module("text", text, true);
  run.add_parameter("logit_scale", scale);
  if (arch == "siglip") run.add_parameter("logit_bias", bias);
  result.first_step = run.begin();
  result.run_dir = run.run_dir();

  const std::string key = vision->input_keys().front();
  auto loss_of = [&](const torch::Tensor& v, const torch::Tensor& t) {
    return arch == "siglip" ? train::siglip_loss(v, t, scale, bias) : train::clip_loss(v, t, scale);
  };
  auto features = [&](const std::vector<int64_t>& idx, const std::vector<std::string>& caps) {
    const Observation obs = corpus_batch(corpus, idx, key, caps);
    return std::pair{vision->encode(obs).x.flatten(1), text->encode(obs).x.flatten(1)};
  };
  // Held-out: every image with its first caption, in batches.
  auto evaluate = [&](double* val_loss) {
    torch::NoGradGuard no_grad;
    vision->train(false), text->train(false);
    std::vector<torch::Tensor> vs, ts;
    std::vector<std::string> caps;
    for (size_t s = 0; s < held_idx.size(); s += static_cast<size_t>(recipe.batch)) {
      std::vector<int64_t> idx(held_idx.begin() + s, held_idx.begin() + std::min(held_idx.size(), s + recipe.batch));
      std::vector<std::string> c;
      for (int64_t i : idx) c.push_back(corpus.captions[i].front());
      auto [v, t] = features(idx, c);
      vs.push_back(v), ts.push_back(t);
      caps.insert(caps.end(), c.begin(), c.end());
    }
    vision->train(true), text->train(true);
    const torch::Tensor V = torch::cat(vs), T = torch::cat(ts);
    const int64_t n = std::min<int64_t>(V.size(0), recipe.batch);
    *val_loss = loss_of(V.narrow(0, 0, n), T.narrow(0, 0, n)).item<double>();
    return zero_shot_retrieval(V, T, caps);
  };

  for (int64_t step = result.first_step; step < recipe.steps; ++step) {
    std::mt19937_64 rng(stage_seed(options.seed, step));
    const std::vector<int64_t> idx = sample_without_replacement(train_idx, recipe.batch, rng);
    std::vector<std::string> caps;
    for (int64_t i : idx) caps.push_back(corpus.captions[i][rng() % corpus.captions[i].size()]);
    torch::manual_seed(stage_seed(options.seed, step, 1));
    // This rank's slice of the global batch; with several ranks every rank gathers all features and
    // takes the loss over the global batch (its gradients reach only its own rows).
    auto [v, t] = features(run.local(idx), run.local(caps));
    if (train::ProcessGroup* group = run.group()) {
      v = train::gather_features(v, *group, "the image features of step " + std::to_string(step));
      t = train::gather_features(t, *group, "the caption features of step " + std::to_string(step));
    }
    const torch::Tensor loss = loss_of(v, t);
    const double norm = run.step(step, loss, [&] {
      if (arch == "clip") train::clamp_logit_scale_(scale);
    });
    double val_loss = -1;
    std::vector<double> extra = {std::nan(""), std::nan(""), scale.item<double>()};
    if (run.validating(step)) {
      if (run.rank0()) {
        result.retrieval = evaluate(&val_loss);
        extra[0] = result.retrieval.image_to_text, extra[1] = result.retrieval.text_to_image;
      }
      run.rank0_done("the validation", step);
    }
    result.last_loss = loss.item<double>();
    run.end_step(step, result.last_loss, norm, recipe.batch, val_loss, extra);
    result.steps = step + 1;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!run.rank0()) return result;  // rank 0 measures and writes the files
  if (result.first_step >= recipe.steps) {  // resumed a finished run: measure again
    double val_loss = 0;
    result.retrieval = evaluate(&val_loss);
    result.steps = recipe.steps;
  }

  const std::map<std::string, std::string> meta = {
      {"format", "vtla-pretrained-tower"}, {"stage", "vtla pretrain vision --arch " + arch},
      {"steps", std::to_string(result.steps)}, {"corpus", fs::path(options.data[0]).filename().string()},
      {"retrieval_image_to_text", std::to_string(result.retrieval.image_to_text)},
      {"retrieval_text_to_image", std::to_string(result.retrieval.text_to_image)},
      {"retrieval_chance", std::to_string(result.retrieval.chance)},
      {"retrieval_image_to_text_top5", std::to_string(result.retrieval.image_to_text_top5)},
      {"retrieval_image_to_text_among_100", std::to_string(result.retrieval.image_to_text_100)},
      {"retrieval_chance_among_100", std::to_string(result.retrieval.chance_100)}};
  result.vision_file = (fs::path(options.out) / (arch + "_vision.safetensors")).string();
  result.text_file = (fs::path(options.out) / (arch + "_text.safetensors")).string();
  save_tensors(result.vision_file, run.state("vision"), meta);
  TensorMap text_state = run.state("text");
  text_state["logit_scale"] = scale.detach().clone();
  if (arch == "siglip") text_state["logit_bias"] = bias.detach().clone();
  save_tensors(result.text_file, text_state, meta);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

}  // namespace vtla::pretrain
