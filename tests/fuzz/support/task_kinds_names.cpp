// The task kind table for the libFuzzer build only. TaskConfig::load checks a task file's `kind:`
// against task_kinds() (sdk/src/tasks/common/kinds.cpp), whose rows also build the MuJoCo
// environments and experts; the fuzz build has no MuJoCo, so it links these rows instead: the same
// names, no environments. The replay test of the main build (tests/unit/fuzz_replay) runs the
// task corpus against the real table.
#include "vtla/core/error.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {

const std::vector<TaskKind>& task_kinds() {
  static const std::vector<TaskKind> kinds = [] {
    std::vector<TaskKind> rows;
    for (const char* name : {"pick_place", "pick_place_soft", "pick_place_hand", "peg_insertion"}) {
      TaskKind k;
      k.name = name;
      rows.push_back(k);
    }
    return rows;
  }();
  return kinds;
}

const TaskKind& task_kind(const std::string& name, const std::string& where) {
  std::string names;
  for (const TaskKind& k : task_kinds()) {
    if (name == k.name) return k;
    names += (names.empty() ? "" : ", ") + k.name;
  }
  throw Error(where, "unknown task kind '" + name + "' (kinds: " + names + ")");
}

}  // namespace vtla::tasks
