// The alignment stage (alignment.hpp).
#include "vtla/pretrain/alignment.hpp"

#include <torch/torch.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include "pretrain/stage_util.hpp"
#include "pretrain/touch_data.hpp"
#include "pretrain/touch_tower.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/policy/pretrained_weights.hpp"
#include "vtla/pretrain/mae.hpp"
#include "vtla/train/contrastive.hpp"
#include "vtla/train/process_group.hpp"

namespace fs = std::filesystem;

namespace vtla::pretrain {

namespace {

torch::Tensor as_float(const torch::Tensor& u8) { return u8.permute({0, 3, 1, 2}).to(torch::kFloat) / 127.5 - 1.0; }

// Frames of a touch set grouped by object and by (object, sensor).
struct FrameIndex {
  std::vector<int64_t> objects;                                    // distinct, sorted
  std::map<int64_t, std::vector<int64_t>> by_object;
  std::map<std::pair<int64_t, std::string>, std::vector<int64_t>> by_sensor;
  explicit FrameIndex(const TouchSet& s) {
    for (int64_t i = 0; i < s.size(); ++i) {
      by_object[s.object[i]].push_back(i);
      by_sensor[{s.object[i], s.sensor[i]}].push_back(i);
    }
    for (const auto& [o, v] : by_object) objects.push_back(o);
  }
};

int64_t pick(const std::vector<int64_t>& v, std::mt19937_64& rng) { return v[rng() % v.size()]; }

// Rows scaled to unit length.
torch::Tensor unit_rows(const torch::Tensor& x) {
  return torch::nn::functional::normalize(x, torch::nn::functional::NormalizeFuncOptions().dim(1));
}

// A frozen encoder's pooled features of `obs`, [B, E].
torch::Tensor features(Encoder& e, const Observation& obs) { return e.encode(obs).x.flatten(1); }

}  // namespace

AlignmentResult align_tactile(const StageOptions& options, PluginRegistry& registry, const StageProgressFn& progress) {
  if (options.data.size() != 1) throw Error("vtla align", "needs one --data ObjTac folder");
  const auto t_start = std::chrono::steady_clock::now();
  StageRun run(options, "align", {"trimodal_loss", "mae_loss", "cross_sensor_loss", "touch_to_text_top1", "logit_scale"},
               progress);
  const train::TrainRecipe& recipe = run.recipe();
  if (run.block("objective").as_string() != "align") throw Error(options.config, "pretrain.objective must be align for this stage");
  const ConfigNode& w = run.block("weights");
  train::TriModalWeights tri;
  tri.vision_language = w.at("vision_language").as_float();
  tri.vision_touch = w.at("vision_touch").as_float();
  tri.touch_language = w.at("touch_language").as_float();
  const double w_cross = w.at("cross_sensor").as_float(), w_mae = w.at("mae").as_float();
  const bool cross = run.block("cross_sensor").as_bool() && w_cross > 0;
  const std::vector<std::string> sensors = run.block("sensors").as_string_list();
  if (cross && sensors.size() != 2)
    throw Error(options.config, "pretrain.sensors must name the two sensors cross-sensor matching pairs");

  const ObjTacDataset data(options.data[0]);
  if (cross) require_objtac_sensors(data, sensors);
  AlignmentResult result;

  // The frozen CLIP towers (stage `vtla pretrain vision --arch clip`) and the tower to align.
  auto vision = registry.create_encoder(run.block("vision"), stage_build(options.seed, 0));
  auto text = registry.create_encoder(run.block("text"), stage_build(options.seed, 1));
  {
    const std::string vf = find_named_weights("clip_vision.safetensors", options.out);
    load_pretrained_encoder(*vision, load_tensors(vf), vf);
    const std::string tf = find_named_weights("clip_text.safetensors", options.out);
    TensorMap t = load_tensors(tf);
    t.erase("logit_scale"), t.erase("logit_bias");
    try {
      text->load_weights(t, /*strict=*/true);
    } catch (const Error& e) {
      throw e.with_context(tf);
    }
  }
  TouchTower tower(registry, run.block("tactile"), stage_build(options.seed, 2), options.config);
  const std::string init = options.init.empty() ? find_named_weights("tac_vit_mae.safetensors", options.out) : options.init;
  tower.load(init);
  const int64_t E = text->output_width();
  if (vision->output_width() != E)
    throw Error(options.config, "pretrain.vision gives " + std::to_string(vision->output_width()) +
                                    "-wide features, pretrain.text " + std::to_string(E));
  // AnyTouch's touch output: projection(post_layernorm(CLS)); the tower gives the post-normed tokens.
  // The projection and the cross-sensor head start from the seed, like every other module.
  torch::manual_seed(stage_seed(options.seed, 0, 30));
  auto projection = std::make_shared<torch::nn::LinearImpl>(torch::nn::LinearOptions(tower.width(), E).bias(false));
  torch::nn::Linear head(E, 1);
  std::shared_ptr<MaeDecoder> decoder;
  if (w_mae > 0) {
    decoder = std::make_shared<MaeDecoder>(tower.decoder_config(run.block("decoder")), stage_build(options.seed, 3));
    const std::string df = find_named_weights("tac_vit_mae_decoder.safetensors", options.out);
    const TensorMap d = load_tensors(df);
    torch::NoGradGuard no_grad;
    for (auto& p : decoder->named_parameters(true)) {
      auto it = d.find(p.key());
      if (it == d.end() || it->second.sizes() != p.value().sizes())
        throw Error(df, "decoder tensor '" + p.key() + "' is missing or has another shape (pretrain.decoder must match the MAE stage's)");
      p.value().copy_(it->second);
    }
  }
  const double mask_ratio = run.block("mask_ratio").as_float();
  const double p0 = run.block("universal_prob").at("start").as_float(), p1 = run.block("universal_prob").at("end").as_float();

  // Data: contact frames with their synchronised video frame, split by object.
  const ObjTacSplit split = split_by_object(data, recipe.val_fraction, options.seed);
  TouchSetOptions to;
  to.tactile_size = static_cast<int>(tower.image_size());
  to.video_size = static_cast<int>(run.block("vision").at("image_size").as_int());
  const TouchSet train_set = load_touch_set(data, split.train, to), val_set = load_touch_set(data, split.val, to);
  const FrameIndex train_ix(train_set), val_ix(val_set);
  result.train_frames = train_set.size(), result.val_frames = val_set.size();
  result.train_objects = static_cast<int64_t>(train_ix.objects.size()), result.val_objects = static_cast<int64_t>(val_ix.objects.size());
  if (train_ix.objects.size() < 2) throw Error(options.data[0], "needs at least two training objects to align");

  // The frozen towers' features, once: the text of every object, the video frame of every touch.
  torch::Tensor text_feat, train_video, val_video;
  {
    torch::NoGradGuard no_grad;
    vision->train(false), text->train(false);
    Observation t;
    for (const auto& o : data.objects()) t.prompt.push_back(objtac_text(o.meta));
    t.state = torch::zeros({static_cast<int64_t>(t.prompt.size()), 1});
    text_feat = features(*text, t);
    result.truncated_texts = count_truncated(registry, run.block("text"), t.prompt);
    const std::string key = vision->input_keys().front();
    auto video_features = [&](const TouchSet& s) {
      std::vector<torch::Tensor> out;
      for (int64_t i = 0; i < s.size(); i += 256) {
        Observation o;
        o.images[key] = s.video.narrow(0, i, std::min<int64_t>(256, s.size() - i));
        out.push_back(features(*vision, o));
      }
      return torch::cat(out);
    };
    train_video = video_features(train_set), val_video = video_features(val_set);
  }
  torch::Tensor scale = torch::full({}, train::kClipLogitScaleInit, torch::kFloat);
  run.add_module("tower", tower.encoder(), true);
  run.add_module("projection", projection, true);
  run.add_module("cross_sensor_head", head.ptr(), true);
  if (decoder) run.add_module("decoder", decoder, true);
  run.add_parameter("logit_scale", scale);
  result.first_step = run.begin();
  result.run_dir = run.run_dir();

  // Data parallel: a step's random draws (sensor rows, masks) are made for the global batch `idx`
  // and each rank encodes its slice [from, from + n) (all of it by default, and in one process).
  auto slice = [](const std::vector<int64_t>& idx, int64_t from, int64_t n) {
    return std::vector<int64_t>(idx.begin() + from, idx.begin() + from + (n < 0 ? static_cast<int64_t>(idx.size()) - from : n));
  };
  auto touch = [&](const TouchSet& s, const std::vector<int64_t>& idx, double universal, uint64_t seed, int64_t from = 0,
                   int64_t n = -1) {
    const std::vector<int64_t> mine = slice(idx, from, n);
    const torch::Tensor images = as_float(s.tactile.index_select(0, torch::tensor(mine, torch::kLong)));
    const torch::Tensor rows = tower.sensor_rows(s, idx, universal, seed).narrow(0, from, static_cast<int64_t>(mine.size()));
    const torch::Tensor tokens = tower.encode(images, {}, rows);
    return projection->forward(tokens.select(1, 0));  // the class token
  };
  auto mae = [&](const TouchSet& s, const std::vector<int64_t>& idx, double universal, uint64_t seed, int64_t from = 0,
                 int64_t n = -1) {
    const std::vector<int64_t> mine = slice(idx, from, n);
    const int64_t k = static_cast<int64_t>(mine.size());
    const torch::Tensor images = as_float(s.tactile.index_select(0, torch::tensor(mine, torch::kLong)));
    PatchMasking m = random_masking(static_cast<int64_t>(idx.size()), tower.patches(), mask_ratio, seed);
    m.keep = m.keep.narrow(0, from, k), m.removed = m.removed.narrow(0, from, k);
    const torch::Tensor tokens = tower.encode(images, m.keep, tower.sensor_rows(s, idx, universal, seed + 1).narrow(0, from, k));
    return masked_patch_mse(decoder->forward(tokens, m.keep, tokens.size(1) - m.keep.size(1)), patchify(images, tower.patch()),
                            m.removed);
  };
  // Cross-sensor pairs: an anchor from one sensor, a candidate from the other, same object or not.
  auto cross_pairs = [&](const FrameIndex& ix, int64_t n, std::mt19937_64& rng) {
    std::vector<int64_t> objs;
    for (int64_t o : ix.objects)
      if (ix.by_sensor.count({o, sensors[0]}) && ix.by_sensor.count({o, sensors[1]})) objs.push_back(o);
    std::vector<int64_t> anchors, candidates;
    std::vector<float> labels;
    if (objs.size() < 2) return std::tuple{anchors, candidates, labels};
    for (int64_t k = 0; k < n; ++k) {
      const int64_t o = pick(objs, rng);
      const int a = static_cast<int>(rng() % 2);
      const bool positive = rng() % 2 == 0;
      int64_t c = o;
      while (!positive && c == o) c = pick(objs, rng);
      anchors.push_back(pick(ix.by_sensor.at({o, sensors[a]}), rng));
      candidates.push_back(pick(ix.by_sensor.at({c, sensors[1 - a]}), rng));
      labels.push_back(positive ? 1.f : 0.f);
    }
    return std::tuple{anchors, candidates, labels};
  };

  // Validation: one fixed frame per held-out object for the loss; every held-out frame for retrieval.
  auto validate = [&](double* touch_to_text, double* cross_acc) {
    torch::NoGradGuard no_grad;
    tower.encoder()->train(false);
    std::mt19937_64 rng(stage_seed(options.seed, 0, 20));
    std::vector<int64_t> idx, objs;
    for (int64_t o : val_ix.objects) idx.push_back(pick(val_ix.by_object.at(o), rng)), objs.push_back(o);
    double loss = 0;
    if (idx.size() >= 2)
      loss = train::trimodal_loss(val_video.index_select(0, torch::tensor(idx, torch::kLong)),
                                  text_feat.index_select(0, torch::tensor(objs, torch::kLong)), touch(val_set, idx, 0, 0), scale, tri)
                 .item<double>();
    // Touch -> text over the held-out objects' texts, every held-out frame.
    const torch::Tensor val_objects = torch::tensor(val_ix.objects, torch::kLong);
    const torch::Tensor texts = unit_rows(text_feat.index_select(0, val_objects));
    int64_t hits = 0;
    for (int64_t s = 0; s < val_set.size(); s += 256) {
      std::vector<int64_t> b(static_cast<size_t>(std::min<int64_t>(256, val_set.size() - s)));
      std::iota(b.begin(), b.end(), s);
      const torch::Tensor t = unit_rows(touch(val_set, b, 0, 0));
      const torch::Tensor best = val_objects.index_select(0, torch::matmul(t, texts.t()).argmax(1));
      for (size_t k = 0; k < b.size(); ++k) hits += best[static_cast<int64_t>(k)].item<int64_t>() == val_set.object[b[k]];
    }
    *touch_to_text = static_cast<double>(hits) / static_cast<double>(std::max<int64_t>(val_set.size(), 1));
    *cross_acc = 0;
    if (cross) {
      auto [a, c, l] = cross_pairs(val_ix, 256, rng);
      if (!a.empty()) {
        const torch::Tensor ta = unit_rows(touch(val_set, a, 0, 0)), tc = unit_rows(touch(val_set, c, 0, 0));
        const torch::Tensor predicted = head->forward(ta * tc).squeeze(1) > 0;
        *cross_acc = (predicted == (torch::tensor(l) > 0.5)).to(torch::kFloat).mean().item<double>();
      }
    }
    tower.encoder()->train(true);
    return loss;
  };
  result.touch_to_text_chance = 1.0 / static_cast<double>(std::max<size_t>(val_ix.objects.size(), 1));

  const int64_t batch = std::min<int64_t>(recipe.batch, static_cast<int64_t>(train_ix.objects.size()));
  if (batch % run.world() != 0)
    throw Error(options.data[0], "its " + std::to_string(train_ix.objects.size()) + " training objects make alignment batches of " +
                                     std::to_string(batch) + " distinct objects, which do not divide over " +
                                     std::to_string(run.world()) + " ranks (set train.batch to a multiple of the ranks, or fewer ranks)");
  const int64_t mine = batch / run.world(), from = run.rank() * mine;                  // this rank's alignment rows
  const int64_t pairs = recipe.batch / run.world(), pairs_from = run.rank() * pairs;  // and cross-sensor pairs
  for (int64_t step = result.first_step; step < recipe.steps; ++step) {
    std::mt19937_64 rng(stage_seed(options.seed, step));
    const double universal = p0 + (p1 - p0) * static_cast<double>(step) / static_cast<double>(std::max<int64_t>(recipe.steps - 1, 1));
    torch::manual_seed(stage_seed(options.seed, step, 1));
    const bool cross_step = cross && step % 2 == 1;
    torch::Tensor loss;
    double tri_value = std::nan(""), mae_value = std::nan(""), cross_value = std::nan("");
    if (!cross_step) {
      const std::vector<int64_t> objs = sample_without_replacement(train_ix.objects, batch, rng);
      std::vector<int64_t> idx;
      for (int64_t o : objs) idx.push_back(pick(train_ix.by_object.at(o), rng));
      // Video and text features are fixed (frozen towers): every rank reads the global rows; the
      // touch features are gathered, so the loss is the global batch's on every rank.
      const torch::Tensor ti = torch::tensor(idx, torch::kLong);
      torch::Tensor t = touch(train_set, idx, universal, stage_seed(options.seed, step, 2), from, mine);
      if (train::ProcessGroup* group = run.group())
        t = train::gather_features(t, *group, "the touch features of step " + std::to_string(step));
      loss = train::trimodal_loss(train_video.index_select(0, ti), text_feat.index_select(0, torch::tensor(objs, torch::kLong)), t,
                                  scale, tri);
      tri_value = loss.item<double>();
      if (decoder) {  // a per-rank mean over equal slices: the ranks' average is the global one
        const torch::Tensor m = mae(train_set, idx, universal, stage_seed(options.seed, step, 3), from, mine);
        mae_value = run.mean(m.item<double>(), step);
        loss = loss + w_mae * m;
      }
    } else {
      auto [a, c, l] = cross_pairs(train_ix, recipe.batch, rng);
      if (a.empty()) throw Error(options.data[0], "no training object was felt by both " + sensors[0] + " and " + sensors[1]);
      const std::vector<float> my_labels(l.begin() + pairs_from, l.begin() + pairs_from + pairs);
      const torch::Tensor bce =
          train::cross_sensor_bce(touch(train_set, a, universal, stage_seed(options.seed, step, 4), pairs_from, pairs),
                                  touch(train_set, c, universal, stage_seed(options.seed, step, 5), pairs_from, pairs),
                                  torch::tensor(my_labels), head);
      cross_value = run.mean(bce.item<double>(), step);
      loss = w_cross * bce;
    }
    const double norm = run.step(step, loss, [&] { train::clamp_logit_scale_(scale); });
    double val = -1, t2t = std::nan("");
    if (run.validating(step)) {
      if (run.rank0()) {
        result.val_loss = val = validate(&result.touch_to_text, &result.cross_sensor_accuracy);
        t2t = result.touch_to_text;
      }
      run.rank0_done("the validation", step);
    }
    result.last_loss = cross_step ? w_cross * cross_value : tri_value + (decoder ? w_mae * mae_value : 0.0);
    run.end_step(step, result.last_loss, norm, static_cast<int64_t>(cross_step ? 2 * recipe.batch : batch), val,
                 {tri_value, mae_value, cross_value, t2t, scale.item<double>()});
    result.steps = step + 1;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!run.rank0()) return result;  // rank 0 measures and writes the file
  if (result.first_step >= recipe.steps) result.val_loss = validate(&result.touch_to_text, &result.cross_sensor_accuracy);

  TensorMap tower_state = run.state("tower");
  tower_state["proj.weight"] = projection->weight.detach().clone();
  result.tower_file = (fs::path(options.out) / "sa_vit.safetensors").string();
  save_tensors(result.tower_file, tower_state,
               {{"format", "vtla-pretrained-tower"}, {"stage", "vtla align"}, {"steps", std::to_string(result.steps)},
                {"touch_to_text_top1", std::to_string(result.touch_to_text)},
                {"cross_sensor_accuracy", std::to_string(result.cross_sensor_accuracy)}});
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

}  // namespace vtla::pretrain
