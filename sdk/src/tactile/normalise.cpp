// The tactile image's first half (paper §4.1): per-channel max-min normalisation of (Fx, Fy, Fz)
// to uint8 and the reshape of each pad's taxels into its grid at its place in the stitched canvas.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

namespace {

double component(const Force3& f, int axis) { return axis == 0 ? f.fx : axis == 1 ? f.fy : f.fz; }

std::string where(const TactileLayout& layout, size_t pad, size_t taxel) {
  return "pad '" + layout.pads[pad].name + "' taxel " + std::to_string(taxel);
}

// The frame must have the layout's shape and finite forces; errors name the pad and taxel.
void check_frame(const TactileLayout& layout, const TactileFrame& frame) {
  if (frame.pads.size() != layout.pads.size())
    throw Error("tactile frame", "has " + std::to_string(frame.pads.size()) + " pads; layout '" + layout.name + "' has " +
                                     std::to_string(layout.pads.size()));
  for (size_t p = 0; p < layout.pads.size(); ++p) {
    if (frame.pads[p].size() != static_cast<size_t>(layout.pads[p].taxels()))
      throw Error("tactile frame", "pad '" + layout.pads[p].name + "' has " + std::to_string(frame.pads[p].size()) +
                                       " taxels; its grid " + std::to_string(layout.pads[p].rows) + "x" +
                                       std::to_string(layout.pads[p].cols) + " has " +
                                       std::to_string(layout.pads[p].taxels()));
    for (size_t t = 0; t < frame.pads[p].size(); ++t)
      for (int a = 0; a < 3; ++a) {
        double v = component(frame.pads[p][t], a);
        if (!std::isfinite(v)) {
          std::ostringstream s;
          s << (a == 0 ? "fx" : a == 1 ? "fy" : "fz") << " is not finite (" << v << ")";
          throw Error("tactile frame", where(layout, p, t) + ": " + s.str());
        }
      }
  }
}

}  // namespace

const char* norm_mode_name(NormMode mode) { return mode == NormMode::Fixed ? "fixed" : "per_frame"; }

NormMode parse_norm_mode(const std::string& text) {
  if (text == "fixed") return NormMode::Fixed;
  if (text == "per_frame") return NormMode::PerFrame;
  throw Error("normalisation mode", "unknown mode '" + text + "' (choices: fixed, per_frame)");
}

uint8_t normalise_value(double value, const ChannelRange& range) {
  double span = range.hi - range.lo;
  if (!(span > 0)) return 0;  // a constant channel carries no information in per-frame mode
  double t = (value - range.lo) / span * 255.0;
  // Round half up; the 1e-9 nudge keeps exact ties (and the fixed-mode byte shift, q + 128) exact
  // despite binary arithmetic.
  double r = std::floor(t + 0.5 + 1e-9);
  return static_cast<uint8_t>(std::clamp(r, 0.0, 255.0));
}

std::vector<ChannelRange> channel_ranges(const TactileLayout& layout, const TactileFrame& frame, NormMode mode) {
  check_frame(layout, frame);
  std::vector<ChannelRange> ranges(3);
  if (mode == NormMode::Fixed) {
    for (int a = 0; a < 3; ++a) ranges[a] = {layout.sensor.min(a), layout.sensor.max(a)};
    return ranges;
  }
  // Per frame: min and max over every taxel of every pad, so pads stay comparable within a frame.
  for (int a = 0; a < 3; ++a) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& pad : frame.pads)
      for (const auto& f : pad) {
        lo = std::min(lo, component(f, a));
        hi = std::max(hi, component(f, a));
      }
    ranges[a] = {lo, hi};
  }
  return ranges;
}

Image::Image(int w, int h, int c, uint8_t fill) : width(w), height(h), channels(c), data(static_cast<size_t>(w) * h * c, fill) {}

Image stitch(const TactileLayout& layout, const TactileFrame& frame, NormMode mode) {
  std::vector<ChannelRange> ranges = channel_ranges(layout, frame, mode);
  // Cells no pad covers read as zero force (no contact), normalised like any taxel.
  Image img(layout.canvas_cols, layout.canvas_rows, 3);
  for (int a = 0; a < 3; ++a) {
    uint8_t background = normalise_value(0.0, ranges[a]);
    for (size_t i = static_cast<size_t>(a); i < img.data.size(); i += 3) img.data[i] = background;
  }
  for (size_t p = 0; p < layout.pads.size(); ++p) {
    const PadGeometry& g = layout.pads[p];
    for (int t = 0; t < g.taxels(); ++t) {
      const Force3& f = frame.pads[p][static_cast<size_t>(t)];
      int row = g.row0 + t / g.cols, col = g.col0 + t % g.cols;  // row-major taxel order
      for (int a = 0; a < 3; ++a) img.at(row, col, a) = normalise_value(component(f, a), ranges[a]);
    }
  }
  return img;
}

ImageOptions default_options(const TactileLayout& layout) { return {layout.mode, layout.size, layout.interpolation}; }

Image tactile_image(const TactileLayout& layout, const TactileFrame& frame, const ImageOptions& options) {
  return resize(stitch(layout, frame, options.mode), options.size, options.size, options.interpolation);
}

}  // namespace vtla::tactile
