// The environment and scripted expert for each task kind (docs/sim.md, "Benchmark tasks").
#include "vtla/bench.hpp"
#include "vtla/bench_hand.hpp"
#include "vtla/bench_peg.hpp"
#include "vtla/bench_pick_place.hpp"
#include "vtla/bench_pick_place_soft.hpp"
#include "vtla/core/error.hpp"

namespace vtla::bench {

TaskEnv::~TaskEnv() = default;
Controller::~Controller() = default;

namespace {

const char* const kKinds = "pick_place, pick_place_soft, pick_place_hand, peg_insertion";

// One kind's scripted expert (Expert, on environment Env) as a controller, rebuilt every episode
// with the episode's seed.
template <class Env, class Expert>
class KindExpertController : public Controller {
 public:
  KindExpertController(ExpertOptions o, const char* kind) : options_(o), kind_(kind) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const auto* e = dynamic_cast<const Env*>(&env);
    if (!e) throw Error(env.task().source, std::string("the ") + kind_ + " expert needs a " + kind_ + " environment");
    ExpertOptions o = options_;
    o.seed = seed;
    expert_ = std::make_unique<Expert>(*e, o);
  }
  Eigen::VectorXd act(TaskEnv& env) override {
    if (!expert_) throw Error("expert", "act() before reset()");
    return expert_->act(static_cast<const Env&>(env));
  }
  int retries() const override { return expert_ ? expert_->retries() : 0; }

 private:
  ExpertOptions options_;
  const char* kind_;
  std::unique_ptr<Expert> expert_;
};

std::unique_ptr<Controller> kind_expert(const std::string& kind, const ExpertOptions& o) {
  if (kind == "pick_place") return std::make_unique<KindExpertController<PickPlaceEnv, ScriptedExpert>>(o, "pick_place");
  if (kind == "pick_place_soft")
    return std::make_unique<KindExpertController<SoftPickPlaceEnv, SoftScriptedExpert>>(o, "pick_place_soft");
  if (kind == "pick_place_hand") return std::make_unique<KindExpertController<PickPlaceHandEnv, HandExpert>>(o, "pick_place_hand");
  if (kind == "peg_insertion") return std::make_unique<KindExpertController<PegInsertionEnv, PegExpert>>(o, "peg_insertion");
  return nullptr;
}

// The kind's expert, chosen when the first episode starts (and again if the kind changes).
class ExpertController : public Controller {
 public:
  explicit ExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    const std::string& kind = env.task().kind;
    if (!inner_ || kind != kind_) {
      inner_ = kind_expert(kind, options_);
      if (!inner_) throw Error(env.task().source, "no scripted expert for task kind '" + kind + "' (kinds: " + kKinds + ")");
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
  if (task.kind == "pick_place_hand") return std::make_unique<PickPlaceHandEnv>(task, std::move(effector), render);
  if (task.kind == "peg_insertion") return std::make_unique<PegInsertionEnv>(task, std::move(effector), render);
  throw Error(task.source, "unknown task kind '" + task.kind + "' (kinds: " + kKinds + ")");
}

std::unique_ptr<Controller> make_expert(ExpertOptions options) { return std::make_unique<ExpertController>(options); }

}  // namespace vtla::bench
