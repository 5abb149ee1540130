// The environment and scripted expert for each task kind (docs/sim.md, "Benchmark tasks").
#include <typeinfo>

#include "vtla/bench.hpp"
#include "vtla/bench_peg.hpp"
#include "vtla/bench_pick_place.hpp"
#include "vtla/bench_pick_place_soft.hpp"
#include "vtla/core/error.hpp"

namespace vtla::bench {

TaskEnv::~TaskEnv() = default;
Controller::~Controller() = default;

namespace {

const char* const kKinds = "pick_place, pick_place_soft, peg_insertion";

// pick_place(_soft): the pick-and-place expert, rebuilt every episode with the episode's seed.
class PickPlaceExpertController : public Controller {
 public:
  explicit PickPlaceExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const auto* pp = dynamic_cast<const PickPlaceEnv*>(&env);
    if (!pp) throw Error(env.task().source, "the pick-and-place expert needs a pick_place environment");
    ExpertOptions o = options_;
    o.seed = seed;
    expert_ = std::make_unique<ScriptedExpert>(*pp, o);
  }
  Eigen::VectorXd act(TaskEnv& env) override {
    if (!expert_) throw Error("expert", "act() before reset()");
    return expert_->act(static_cast<const PickPlaceEnv&>(env));
  }
  int retries() const override { return expert_ ? expert_->retries() : 0; }

 private:
  ExpertOptions options_;
  std::unique_ptr<ScriptedExpert> expert_;
};

// pick_place_soft: the soft-object expert, rebuilt every episode with the episode's seed.
class SoftPickPlaceExpertController : public Controller {
 public:
  explicit SoftPickPlaceExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const auto* soft = dynamic_cast<const SoftPickPlaceEnv*>(&env);
    if (!soft) throw Error(env.task().source, "the soft-object expert needs a pick_place_soft environment");
    ExpertOptions o = options_;
    o.seed = seed;
    expert_ = std::make_unique<SoftScriptedExpert>(*soft, o);
  }
  Eigen::VectorXd act(TaskEnv& env) override {
    if (!expert_) throw Error("expert", "act() before reset()");
    return expert_->act(static_cast<const SoftPickPlaceEnv&>(env));
  }
  int retries() const override { return expert_ ? expert_->retries() : 0; }

 private:
  ExpertOptions options_;
  std::unique_ptr<SoftScriptedExpert> expert_;
};

// peg_insertion: the peg expert, rebuilt every episode with the episode's seed.
class PegExpertController : public Controller {
 public:
  explicit PegExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const auto* peg = dynamic_cast<const PegInsertionEnv*>(&env);
    if (!peg) throw Error(env.task().source, "the peg-insertion expert needs a peg_insertion environment");
    ExpertOptions o = options_;
    o.seed = seed;
    expert_ = std::make_unique<PegExpert>(*peg, o);
  }
  Eigen::VectorXd act(TaskEnv& env) override {
    if (!expert_) throw Error("expert", "act() before reset()");
    return expert_->act(static_cast<const PegInsertionEnv&>(env));
  }
  int retries() const override { return expert_ ? expert_->retries() : 0; }

 private:
  ExpertOptions options_;
  std::unique_ptr<PegExpert> expert_;
};

// The kind's expert, chosen when the first episode starts.
class ExpertController : public Controller {
 public:
  explicit ExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const std::string& kind = env.task().kind;
    if (!inner_ || kind != kind_) {
      if (kind == "pick_place") inner_ = std::make_unique<PickPlaceExpertController>(options_);
      else if (kind == "pick_place_soft") inner_ = std::make_unique<SoftPickPlaceExpertController>(options_);
      else if (kind == "peg_insertion") inner_ = std::make_unique<PegExpertController>(options_);
      else throw Error(env.task().source, "no scripted expert for task kind '" + kind + "' (kinds: " + kKinds + ")");
      kind_ = kind;
    }
    inner_->reset(env, seed);
  }
  Eigen::VectorXd act(TaskEnv& env) override {
    if (!inner_) throw Error("expert", "act() before reset()");
    return inner_->act(env);
  }
  int retries() const override { return inner_ ? inner_->retries() : 0; }

 private:
  ExpertOptions options_;
  std::string kind_;
  std::unique_ptr<Controller> inner_;
};

}  // namespace

std::unique_ptr<TaskEnv> make_env(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render) {
  if (task.kind == "pick_place") return std::make_unique<PickPlaceEnv>(task, std::move(effector), render);
  if (task.kind == "pick_place_soft") return std::make_unique<SoftPickPlaceEnv>(task, std::move(effector), render);
  if (task.kind == "peg_insertion") return std::make_unique<PegInsertionEnv>(task, std::move(effector), render);
  throw Error(task.source, "unknown task kind '" + task.kind + "' (kinds: " + kKinds + ")");
}

std::unique_ptr<Controller> make_expert(ExpertOptions options) { return std::make_unique<ExpertController>(options); }

}  // namespace vtla::bench
