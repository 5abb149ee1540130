// Crop + rotation + resize in one affine warp, then colour jitter (augment.hpp).
#include "vtla/train/augment.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vtla/core/error.hpp"

namespace vtla::train {

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

AugmentDraw draw_augmentation(const AugmentSpec& spec, bool wrist, std::mt19937_64& rng) {
  AugmentDraw d;
  if (!spec.enabled) return d;
  if (!wrist) {
    d.crop = spec.crop_scale;
    d.offset_x = uniform(rng, 0, 1);
    d.offset_y = uniform(rng, 0, 1);
    d.angle_deg = uniform(rng, -spec.rotate_deg, spec.rotate_deg);
  }
  d.brightness = uniform(rng, 1 - spec.brightness, 1 + spec.brightness);
  d.contrast = uniform(rng, 1 - spec.contrast, 1 + spec.contrast);
  d.saturation = uniform(rng, 1 - spec.saturation, 1 + spec.saturation);
  return d;
}

void augment_image(const uint8_t* src, int height, int width, const AugmentDraw& d, uint8_t* dst) {
  if (height < 1 || width < 1) throw Error("augment_image", "image must be at least 1 x 1");
  if (!(d.crop > 0 && d.crop <= 1)) throw Error("augment_image", "crop fraction must be in (0, 1]");
  const cv::Mat in(height, width, CV_8UC3, const_cast<uint8_t*>(src));
  cv::Mat out(height, width, CV_8UC3, dst);
  const bool warp = d.crop < 1 || d.angle_deg != 0;
  if (warp) {
    // The crop window (cw x ch at x0, y0), its centre c; dst = s R (src - c) + dst centre.
    const double cw = d.crop * width, ch = d.crop * height;
    const double x0 = d.offset_x * (width - cw), y0 = d.offset_y * (height - ch);
    const double cx = x0 + cw / 2, cy = y0 + ch / 2;
    const double a = d.angle_deg * M_PI / 180.0, sx = width / cw, sy = height / ch;
    const double c = std::cos(a), s = std::sin(a);
    // Pixel centres: a pixel (i, j) covers [i, i+1); OpenCV maps pixel centres, so shift by 0.5.
    cv::Matx23d M(sx * c, -sx * s, 0, sy * s, sy * c, 0);
    const double px = cx - 0.5, py = cy - 0.5, qx = width / 2.0 - 0.5, qy = height / 2.0 - 0.5;
    M(0, 2) = qx - (M(0, 0) * px + M(0, 1) * py);
    M(1, 2) = qy - (M(1, 0) * px + M(1, 1) * py);
    cv::warpAffine(in, out, M, out.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
  } else {
    std::memcpy(dst, src, static_cast<size_t>(height) * width * 3);
  }
  if (d.brightness == 1 && d.contrast == 1 && d.saturation == 1) return;
  // Colour jitter in float: brightness scales; contrast blends with the image's mean grey;
  // saturation blends each pixel with its own grey (ITU-R 601 luma, as torchvision).
  const size_t n = static_cast<size_t>(height) * width;
  std::vector<float> px(n * 3);
  for (size_t i = 0; i < n * 3; ++i) px[i] = std::min(255.0f, static_cast<float>(dst[i] * d.brightness));
  auto grey = [&](size_t i) { return 0.299f * px[3 * i] + 0.587f * px[3 * i + 1] + 0.114f * px[3 * i + 2]; };
  if (d.contrast != 1) {
    double mean = 0;
    for (size_t i = 0; i < n; ++i) mean += grey(i);
    const float m = static_cast<float>(mean / static_cast<double>(n)), k = static_cast<float>(d.contrast);
    for (auto& v : px) v = std::clamp(m + (v - m) * k, 0.0f, 255.0f);
  }
  if (d.saturation != 1) {
    const float k = static_cast<float>(d.saturation);
    for (size_t i = 0; i < n; ++i) {
      const float g = grey(i);
      for (int ch = 0; ch < 3; ++ch) px[3 * i + ch] = std::clamp(g + (px[3 * i + ch] - g) * k, 0.0f, 255.0f);
    }
  }
  for (size_t i = 0; i < n * 3; ++i) dst[i] = static_cast<uint8_t>(std::lround(px[i]));
}

}  // namespace vtla::train
