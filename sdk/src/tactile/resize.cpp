// The tactile image's last step: the stitched canvas resized to the encoder's input with OpenCV.
#include <opencv2/imgproc.hpp>

#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

const char* interp_name(Interp interp) { return interp == Interp::Area ? "area" : "linear"; }

Interp parse_interp(const std::string& text) {
  if (text == "area") return Interp::Area;
  if (text == "linear") return Interp::Linear;
  throw Error("interpolation", "unknown interpolation '" + text + "' (choices: area, linear)");
}

Image resize(const Image& image, int width, int height, Interp interp) {
  if (image.width < 1 || image.height < 1 || image.channels < 1 || image.channels > 4 ||
      image.data.size() != static_cast<size_t>(image.width) * image.height * image.channels)
    throw Error("resize", "malformed image " + std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                              std::to_string(image.channels) + " with " + std::to_string(image.data.size()) + " bytes");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error("resize", "target size " + std::to_string(width) + "x" + std::to_string(height) + " must be 1..16384");
  Image out(width, height, image.channels);
  // Wrap both buffers (no copies); cv::resize writes straight into `out`.
  const int type = CV_8UC(image.channels);
  cv::Mat src(image.height, image.width, type, const_cast<uint8_t*>(image.data.data()));
  cv::Mat dst(height, width, type, out.data.data());
  cv::resize(src, dst, dst.size(), 0, 0, interp == Interp::Area ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

}  // namespace vtla::tactile
