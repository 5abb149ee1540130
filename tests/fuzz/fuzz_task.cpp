// Fuzz target: a task file (configs/tasks/*.yaml) as TaskConfig::load reads it, beside copies of
// the shipped robots/ and sensors/ folders so its relative paths can resolve, then what
// `vtla task show` and the collectors compute from it: the object lists, each object's lookup, an
// episode plan over the seen objects and each planned cell's table position.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tasks/task.hpp"

namespace {

// scratch/task/{robots,sensors} hold the shipped files the task files name (../robots/..., ...).
std::string task_path() {
  static const std::string path = [] {
    namespace fs = std::filesystem;
    const fs::path dir = vtla::fuzz::scratch_dir() / "task";
    for (const char* sub : {"robots", "sensors"}) {
      fs::create_directories(dir / sub);
      for (const auto& e : fs::directory_iterator(vtla::fuzz::source_file(std::string("configs/") + sub)))
        if (e.is_regular_file()) fs::copy_file(e.path(), dir / sub / e.path().filename(), fs::copy_options::overwrite_existing);
    }
    return (dir / "tasks" / "task.yaml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = task_path();
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  vtla::fuzz::write_scratch("task/tasks/task.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const vtla::tasks::TaskConfig task = vtla::tasks::TaskConfig::load(path);
    for (bool unseen : {false, true})
      for (const std::string& name : task.object_names(unseen)) (void)task.object(name);
    const std::vector<std::string> seen = task.object_names(false);
    if (!seen.empty()) {
      for (const vtla::tasks::EpisodePlan& p : vtla::tasks::plan_episodes(task, seen, 8, 1)) {
        if (p.cell < 0 || p.cell >= task.grid_cells()) throw std::logic_error("planned cell outside the grid");
        const std::array<double, 2> xy = task.grid_xy(p.cell);
        if (!std::isfinite(xy[0]) || !std::isfinite(xy[1])) throw std::logic_error("non-finite grid position");
      }
    }
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}
