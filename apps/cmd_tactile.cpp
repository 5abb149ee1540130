// vtla tactile render|layout|stability: tactile images from per-taxel forces, a layout's pads, and
// the steadiness of recorded pressure (cmd_tactile_stability.cpp).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::cli {

namespace {

struct RenderArgs {
  std::string forces, layout, out, raw, mode, interp, view = "colormap";
  int size = 0;  // 0: the layout's image.size
  uint64_t seed = 0;
};

void render(const RenderArgs& a) {
  using namespace vtla::tactile;
  TactileLayout layout = TactileLayout::load(a.layout);
  ImageOptions opt = default_options(layout);
  if (a.size) opt.size = a.size;
  if (!a.mode.empty()) opt.mode = parse_norm_mode(a.mode);
  if (!a.interp.empty()) opt.interpolation = parse_interp(a.interp);
  View view = parse_view(a.view);
  // Forces as the sensor reports them: noise (if the layout sets noise_std) and quantisation.
  SensorModel sensor(layout.sensor, a.seed);
  TactileFrame frame = sensor.measure(read_forces_csv(a.forces, layout));
  Image img = tactile_image(layout, frame, opt);
  write_png(a.out, visualise(img, view));
  if (!a.raw.empty()) {
    write_safetensors(a.raw, {{"image", StDtype::U8, {img.height, img.width, 3}, img.data.data(), img.data.size()}},
                      {{"layout", layout.name}, {"mode", norm_mode_name(opt.mode)},
                       {"interpolation", interp_name(opt.interpolation)}, {"channels", "fx,fy,fz"}});
  }
  std::cout << "tactile image " << img.width << "x" << img.height << " (" << layout.pads.size() << " pads, "
            << layout.total_taxels() << " taxels, canvas " << layout.canvas_rows << "x" << layout.canvas_cols << ", "
            << norm_mode_name(opt.mode) << ", " << interp_name(opt.interpolation) << ") -> " << a.out
            << (a.raw.empty() ? "" : ", " + a.raw) << "\n";
}

}  // namespace

void add_tactile_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("tactile", "Tactile images from per-taxel forces; sensor layouts");
  cmd->require_subcommand(1);

  auto args = std::make_shared<RenderArgs>();
  auto* r = cmd->add_subcommand("render", "Render a forces CSV (pad,taxel,fx,fy,fz in N) into a tactile image");
  r->add_option("--forces", args->forces, "Forces CSV: header pad,taxel,fx,fy,fz, one row per taxel")->required();
  r->add_option("--layout", args->layout, "Sensor layout (configs/sensors/<name>.yaml)")->required();
  r->add_option("--size", args->size, "Output size N (N x N); default: the layout's image.size")->check(CLI::Range(1, 8192));
  r->add_option("--out", args->out, "PNG picture to write")->required();
  r->add_option("--raw", args->raw, "Also write the uint8 image tensor 'image' [H,W,3] as safetensors");
  r->add_option("--mode", args->mode, "Normalisation: fixed (default) or per_frame");
  r->add_option("--interp", args->interp, "Resize interpolation: area (default) or linear");
  r->add_option("--view", args->view, "PNG: colormap (Fz through viridis, default) or rgb (R=Fx, G=Fy, B=Fz)");
  r->add_option("--seed", args->seed, "Noise seed (when the layout's sensor has noise_std > 0)");
  r->callback([args] { render(*args); });

  auto file = std::make_shared<std::string>();
  auto* l = cmd->add_subcommand("layout", "One line per pad, in stitching order");
  l->add_option("file", *file, "Sensor layout YAML")->required();
  l->callback([file] {
    tactile::TactileLayout layout = tactile::TactileLayout::load(*file);
    for (const auto& p : layout.pads)
      std::cout << "pad " << p.name << " taxels " << p.taxels() << " grid " << p.rows << "x" << p.cols << "\n";
  });
  add_tactile_stability(*cmd);
}

}  // namespace vtla::cli
