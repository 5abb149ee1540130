// The `train:` block (recipe.hpp): schemas per sub-block, defaults, and the range checks the
// schema cannot express (betas, the schedule's order of steps, fractions).
#include "vtla/train/recipe.hpp"

#include <algorithm>

#include "vtla/core/error.hpp"
#include "vtla/core/param_schema.hpp"

namespace vtla::train {

namespace {

constexpr VtlaParamSpec kTrain[] = {
    Param("steps", "int").def("1000").min(1).doc("optimiser steps"),
    Param("batch", "int").def("32").min(1).doc("global batch, split over the ranks"),
    Param("n_obs_steps", "int").def("0").min(0).max(16)
        .doc("observation steps per sample (Diffusion Policy: 2); 0 = the policy's policy.observation.history, which any other value must equal"),
    Param("optimizer", "map").def("{}").doc("type, betas, eps, weight_decay, no_decay"),
    Param("schedule", "map").def("{}").doc("type, peak_lr, warmup_steps, decay_steps, final_lr"),
    Param("clip_grad_norm", "float").def("1.0").min(0).doc("global gradient-norm clip; 0 = none"),
    Param("ema", "map").def("{enabled: false}").doc("enabled, decay, power"),
    Param("augment", "map").def("{}").doc("camera augmentation (training only)"),
    Param("validation", "map").def("{}").doc("fraction of episodes held out, every, batches"),
    Param("checkpoint", "map").def("{}").doc("every, keep"),
    Param("log_every", "int").def("50").min(1).doc("steps between metrics.csv rows"),
    Param("loader", "map").def("{}").doc("workers, prefetch"),
    Param("freeze", "string_list").def("[]").doc("state-dict prefixes that do not train (encoders.0, fusion, ...)"),
};

constexpr VtlaParamSpec kOptimizer[] = {
    Param("type", "choice").choices("adamw|adam").def("adamw").doc("adamw: decoupled weight decay"),
    Param("betas", "float_list").def("[0.9, 0.999]").doc("Adam's (beta1, beta2)"),
    Param("eps", "float").def("1.0e-8").min(0).doc("Adam's epsilon"),
    Param("weight_decay", "float").def("0.0").min(0).doc("weight decay"),
    Param("no_decay", "string_list").def("[]").doc("name fragments of parameters without weight decay"),
};

constexpr VtlaParamSpec kSchedule[] = {
    Param("type", "choice").choices("cosine|constant").def("cosine").doc("after the linear warmup"),
    Param("peak_lr", "float").def("1.0e-4").min(0).doc("the rate after warmup"),
    Param("warmup_steps", "int").def("0").min(0).doc("linear warmup from peak / (warmup + 1)"),
    Param("decay_steps", "int").def("0").min(0).doc("cosine: the step the decay ends at; 0 = the run's steps"),
    Param("final_lr", "float").def("0.0").min(0).doc("cosine: the rate from decay_steps on"),
};

constexpr VtlaParamSpec kEma[] = {
    Param("enabled", "bool").def("true").doc("keep an exponential moving average of the weights (the policy a checkpoint holds)"),
    Param("decay", "float").def("0.99").min(0).max(1).doc("the (maximum) decay"),
    Param("power", "float").def("0.0").min(0).doc("warmup: decay_t = min(decay, 1 - (1 + t)^-power); 0 = off"),
};

constexpr VtlaParamSpec kAugment[] = {
    Param("enabled", "bool").def("true").doc("augment camera images while training"),
    Param("crop_scale", "float").def("0.95").min(0.05).max(1).doc("random crop to this fraction of each side, resized back"),
    Param("rotate_deg", "float").def("5.0").min(0).max(45).doc("random rotation within +- this many degrees"),
    Param("brightness", "float").def("0.3").min(0).max(1).doc("brightness factor 1 +- x"),
    Param("contrast", "float").def("0.4").min(0).max(1).doc("contrast factor 1 +- x"),
    Param("saturation", "float").def("0.5").min(0).max(1).doc("saturation factor 1 +- x"),
    Param("wrist_cameras", "string_list").def("[images/wrist]").doc("cameras that get colour jitter only"),
};

constexpr VtlaParamSpec kValidation[] = {
    Param("fraction", "float").def("0.1").min(0).max(0.9).doc("episodes held out (split by episode, never by frame)"),
    Param("every", "int").def("500").min(0).doc("steps between validation passes; 0 = never"),
    Param("batches", "int").def("8").min(1).doc("batches per validation pass"),
};

constexpr VtlaParamSpec kCheckpoint[] = {
    Param("every", "int").def("500").min(1).doc("steps between checkpoints"),
    Param("keep", "int").def("3").min(1).doc("newest step directories kept (plus `last`)"),
};

constexpr VtlaParamSpec kLoader[] = {
    Param("workers", "int").def("2").min(0).max(64).doc("loader threads; 0 = load on the training thread"),
    Param("prefetch", "int").def("4").min(1).max(256).doc("batches queued ahead of the step"),
};

template <size_t N>
ParamSchema schema(const char* owner, const VtlaParamSpec (&p)[N]) {
  return ParamSchema{owner, p, N};
}

// The checker keeps a block's `type` key as it is (it names plugin types elsewhere), so the
// recipe's own `type` choices are checked here.
std::string type_of(const ConfigNode& block, const std::string& what, const std::string& fallback,
                    const std::vector<std::string>& choices) {
  const std::string t = block.get_string("type", fallback);
  for (const auto& c : choices)
    if (t == c) return t;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw Error((block.has("type") ? block.at("type").loc() : block.loc()).str(),
              what + ".type '" + t + "' is not one of " + list);
}

}  // namespace

ConfigNode TrainRecipe::checked(const ConfigNode& train) {
  const ConfigNode in = train.is_null() ? ConfigNode::map(train.loc()) : train;
  if (!in.is_map()) throw Error(in.loc().str(), "train: must be a map of the recipe's keys (docs/training.md)");
  ConfigNode c = check_params(in, schema("train", kTrain));
  c.set("optimizer", check_params(c.at("optimizer"), schema("train.optimizer", kOptimizer)));
  c.set("schedule", check_params(c.at("schedule"), schema("train.schedule", kSchedule)));
  c.set("ema", check_params(c.at("ema"), schema("train.ema", kEma)));
  c.set("augment", check_params(c.at("augment"), schema("train.augment", kAugment)));
  c.set("validation", check_params(c.at("validation"), schema("train.validation", kValidation)));
  c.set("checkpoint", check_params(c.at("checkpoint"), schema("train.checkpoint", kCheckpoint)));
  c.set("loader", check_params(c.at("loader"), schema("train.loader", kLoader)));
  return c;
}

TrainRecipe TrainRecipe::from_config(const ConfigNode& train) {
  const ConfigNode c = checked(train);
  TrainRecipe r;
  r.steps = c.at("steps").as_int();
  r.batch = c.at("batch").as_int();
  r.n_obs_steps = c.at("n_obs_steps").as_int();
  r.clip_grad_norm = c.at("clip_grad_norm").as_float();
  r.log_every = c.at("log_every").as_int();
  r.freeze = c.at("freeze").as_string_list();

  const ConfigNode& o = c.at("optimizer");
  r.optimizer.type = type_of(o, "train.optimizer", "adamw", {"adamw", "adam"});
  const std::vector<double> betas = o.at("betas").as_float_list();
  if (betas.size() != 2 || !(betas[0] >= 0 && betas[0] < 1) || !(betas[1] >= 0 && betas[1] < 1))
    throw Error(o.at("betas").loc().str(), "train.optimizer.betas must be two numbers in [0, 1)");
  r.optimizer.beta1 = betas[0];
  r.optimizer.beta2 = betas[1];
  r.optimizer.eps = o.at("eps").as_float();
  r.optimizer.weight_decay = o.at("weight_decay").as_float();
  r.optimizer.no_decay = o.at("no_decay").as_string_list();

  const ConfigNode& s = c.at("schedule");
  r.schedule.type = type_of(s, "train.schedule", "cosine", {"cosine", "constant"});
  r.schedule.peak_lr = s.at("peak_lr").as_float();
  r.schedule.warmup_steps = s.at("warmup_steps").as_int();
  r.schedule.decay_steps = s.at("decay_steps").as_int();
  // 0: the decay follows the run's length (a run shorter than its warmup only warms up).
  if (r.schedule.decay_steps == 0) r.schedule.decay_steps = std::max(r.steps, r.schedule.warmup_steps + 1);
  r.schedule.final_lr = s.at("final_lr").as_float();
  if (!(r.schedule.peak_lr > 0)) throw Error(s.at("peak_lr").loc().str(), "train.schedule.peak_lr must be > 0");
  if (r.schedule.final_lr > r.schedule.peak_lr)
    throw Error(s.at("final_lr").loc().str(), "train.schedule.final_lr must not exceed peak_lr");
  if (r.schedule.type == "cosine" && r.schedule.decay_steps <= r.schedule.warmup_steps)
    throw Error(s.at("decay_steps").loc().str(), "train.schedule.decay_steps (" + std::to_string(r.schedule.decay_steps) +
                                                     ") must exceed warmup_steps (" + std::to_string(r.schedule.warmup_steps) + ")");

  const ConfigNode& e = c.at("ema");
  r.ema.enabled = e.at("enabled").as_bool();
  r.ema.decay = e.at("decay").as_float();
  r.ema.power = e.at("power").as_float();

  const ConfigNode& a = c.at("augment");
  r.augment.enabled = a.at("enabled").as_bool();
  r.augment.crop_scale = a.at("crop_scale").as_float();
  r.augment.rotate_deg = a.at("rotate_deg").as_float();
  r.augment.brightness = a.at("brightness").as_float();
  r.augment.contrast = a.at("contrast").as_float();
  r.augment.saturation = a.at("saturation").as_float();
  r.augment.wrist_cameras = a.at("wrist_cameras").as_string_list();

  const ConfigNode& v = c.at("validation");
  r.val_fraction = v.at("fraction").as_float();
  r.val_every = v.at("every").as_int();
  r.val_batches = v.at("batches").as_int();
  const ConfigNode& k = c.at("checkpoint");
  r.checkpoint_every = k.at("every").as_int();
  r.keep_checkpoints = k.at("keep").as_int();
  const ConfigNode& l = c.at("loader");
  r.loader_workers = l.at("workers").as_int();
  r.prefetch = l.at("prefetch").as_int();
  return r;
}

}  // namespace vtla::train
