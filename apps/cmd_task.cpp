// vtla task: the manipulation tasks. `list` names the task kinds, then every task file on the config
// path with its kind and objects; `show` renders a task's cameras (and the tactile image) after an
// optional number of scripted-expert steps, for docs/tasks.md's pictures and for checking a new
// task file by eye.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::cli {

namespace {

namespace fs = std::filesystem;

struct ShowArgs {
  std::string task = "pick_place_gripper", object, out, mode = "per_frame";
  uint64_t seed = 0;
  int cell = 4, steps = 0, size = 256;
};

// The task kinds, then every task file on the config path with its kind and objects.
void list_tasks() {
  for (const tasks::TaskKind& k : tasks::task_kinds()) std::cout << "kind " << k.name << ": " << k.summary << "\n";
  for (const std::string& dir : default_config_dirs()) {
    const fs::path tasks = fs::path(dir) / "tasks";
    if (!fs::is_directory(tasks)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(tasks))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const tasks::TaskConfig t = tasks::TaskConfig::load(f.string());
      std::string train, unseen;
      for (const auto& o : t.object_names(false)) train += (train.empty() ? "" : ",") + o;
      for (const auto& o : t.object_names(true)) unseen += (unseen.empty() ? "" : ",") + o;
      std::cout << t.name << "  kind " << t.kind << "  objects " << train << (unseen.empty() ? "" : "  unseen " + unseen)
                << "  (" << f.string() << ")\n";
    }
  }
}

void save_rgb(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height) {
  tactile::Image img(width, height, 3);
  img.data = rgb;
  tactile::write_png(path, img);
  std::cout << "wrote " << path << "\n";
}

void show(const ShowArgs& a) {
  tasks::TaskConfig task = tasks::TaskConfig::load(tasks::find_task(a.task));
  task.image_width = task.image_height = a.size;
  const std::string object = a.object.empty() ? task.objects.front().name : task.object(a.object).name;
  const auto env = tasks::make_env(task, tasks::make_effector(task, default_registry()), true);
  env->reset(object, a.seed, a.cell);
  const auto expert = tasks::make_expert({true, a.seed, 3});
  expert->reset(*env, a.seed);
  for (int i = 0; i < a.steps && !env->done(); ++i) env->step(expert->act(*env).action);
  fs::create_directories(a.out);
  const std::string stem = (fs::path(a.out) / (task.name + "_" + object)).string();
  save_rgb(stem + "_base.png", env->render("base"), a.size, a.size);
  save_rgb(stem + "_wrist.png", env->render("wrist"), a.size, a.size);
  const tactile::TactileLayout layout = tactile::TactileLayout::load(task.layout);
  const tasks::TaskObservation o = env->observe();
  tactile::ImageOptions opt = tactile::default_options(layout);
  opt.size = a.size;
  opt.mode = tactile::parse_norm_mode(a.mode);  // per_frame: light grips stay visible in a picture
  tactile::write_png(stem + "_tactile.png", tactile::visualise(tactile::tactile_image(layout, o.tactile, opt), tactile::View::Colormap));
  std::cout << "wrote " << stem << "_tactile.png (after " << env->steps() << " expert steps)\n";
}

}  // namespace

void add_task_command(CLI::App& app) {
  auto* c = app.add_subcommand("task", "Benchmark task files: list them, render one");
  c->require_subcommand(1);
  c->add_subcommand("list", "The task kinds, then every task on the config path: kind, training and unseen objects")->callback(list_tasks);
  auto a = std::make_shared<ShowArgs>();
  auto* s = c->add_subcommand("show", "Render a task's base and wrist cameras and its tactile image to PNGs");
  s->add_option("--task", a->task, "Task name (configs/tasks/<name>.yaml) or file")->capture_default_str();
  s->add_option("--object", a->object, "Object id (default: the task's first)");
  s->add_option("--seed", a->seed, "Episode seed");
  s->add_option("--cell", a->cell, "Grid cell of the initial pose")->capture_default_str();
  s->add_option("--steps", a->steps, "Scripted-expert steps before the pictures (e.g. mid-grasp)")->check(CLI::Range(0, 100000));
  s->add_option("--size", a->size, "Image width and height [px]")->check(CLI::Range(16, 2048))->capture_default_str();
  s->add_option("--tactile-mode", a->mode, "Tactile normalisation: fixed (the encoder's) or per_frame")->capture_default_str();
  s->add_option("--out", a->out, "Output directory")->required();
  s->callback([a] { show(*a); });
}

}  // namespace vtla::cli
