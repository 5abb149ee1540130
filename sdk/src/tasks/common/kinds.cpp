// The table of task kinds (task.hpp, task_kinds()): each kind's environment and scripted expert,
// and the controller that picks the expert of whatever environment it drives.
#include "vtla/core/error.hpp"
#include "vtla/tasks/peg_insertion.hpp"
#include "vtla/tasks/pick_place.hpp"
#include "vtla/tasks/pick_place_hand.hpp"
#include "vtla/tasks/pick_place_soft.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {

TaskEnv::~TaskEnv() = default;
Controller::~Controller() = default;

namespace {

// One kind's scripted expert (Expert, on environment Env) as the controller of one episode.
template <class Env, class Expert>
class KindExpert : public Controller {
 public:
  KindExpert(const Env& env, const ExpertOptions& o) : expert_(env, o) {}
  void reset(TaskEnv&, uint64_t) override {}
  ControlStep act(TaskEnv& env) override { return {expert_.act(static_cast<const Env&>(env)), std::nullopt}; }
  int retries() const override { return expert_.retries(); }

 private:
  Expert expert_;
};

// The table row of a kind whose environment is Env and whose expert is Expert.
template <class Env, class Expert>
TaskKind kind_row(const char* name, const char* summary) {
  TaskKind k;
  k.name = name;
  k.summary = summary;
  k.make_env = [](const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render) {
    return std::unique_ptr<TaskEnv>(std::make_unique<Env>(task, std::move(effector), render));
  };
  k.make_expert = [name](const TaskEnv& env, const ExpertOptions& o) -> std::unique_ptr<Controller> {
    const auto* e = dynamic_cast<const Env*>(&env);
    if (!e)
      throw Error(env.task().source, std::string("the ") + name + " expert needs a " + name + " environment; task " +
                                         env.task().name + " is of kind " + env.task().kind);
    return std::make_unique<KindExpert<Env, Expert>>(*e, o);
  };
  return k;
}

std::string kind_names() {
  std::string s;
  for (const TaskKind& k : task_kinds()) s += (s.empty() ? "" : ", ") + k.name;
  return s;
}

// The kind's expert, rebuilt for every episode with the episode's seed.
class ExpertController : public Controller {
 public:
  explicit ExpertController(ExpertOptions o) : options_(o) {}
  void reset(TaskEnv& env, uint64_t seed) override {
    ExpertOptions o = options_;
    o.seed = seed;
    inner_ = task_kind(env.task().kind, env.task().source).make_expert(env, o);
  }
  ControlStep act(TaskEnv& env) override {
    if (!inner_) throw Error("expert", "act() before reset()");
    return inner_->act(env);
  }
  int retries() const override { return inner_ ? inner_->retries() : 0; }

 private:
  ExpertOptions options_;
  std::unique_ptr<Controller> inner_;
};

}  // namespace

const std::vector<TaskKind>& task_kinds() {
  static const std::vector<TaskKind> kinds = {
      kind_row<PickPlaceEnv, PickPlaceExpert>(
          "pick_place", "UR5 + parallel gripper picks a rigid box or cylinder and puts it on a plate"),
      kind_row<SoftPickPlaceEnv, PickPlaceExpert>(
          "pick_place_soft", "UR5 + parallel gripper picks a soft composite body (sponge, towel) and puts it on a plate"),
      kind_row<PickPlaceHandEnv, HandExpert>("pick_place_hand",
                                             "UR5 + 16-joint hand stands a bottle on a plate with a side grasp"),
      kind_row<PegInsertionEnv, PegExpert>(
          "peg_insertion", "UR5 + parallel gripper inserts a square, triangular or round peg into a tight hole"),
  };
  return kinds;
}

const TaskKind& task_kind(const std::string& name, const std::string& where) {
  for (const TaskKind& k : task_kinds())
    if (name == k.name) return k;
  throw Error(where, "unknown task kind '" + name + "' (kinds: " + kind_names() + ")");
}

std::unique_ptr<TaskEnv> make_env(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render) {
  return task_kind(task.kind, task.source).make_env(task, std::move(effector), render);
}

std::unique_ptr<Controller> make_expert(ExpertOptions options) { return std::make_unique<ExpertController>(options); }

}  // namespace vtla::tasks
