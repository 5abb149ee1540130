// Pictures of tactile images for people, and PNG output.
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "data/atomic_file.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

const char* view_name(View view) { return view == View::Colormap ? "colormap" : "rgb"; }

View parse_view(const std::string& text) {
  if (text == "colormap") return View::Colormap;
  if (text == "rgb") return View::Rgb;
  throw Error("view", "unknown view '" + text + "' (choices: colormap, rgb)");
}

Image visualise(const Image& tactile, View view) {
  if (tactile.channels != 3 || tactile.data.size() != static_cast<size_t>(tactile.width) * tactile.height * 3)
    throw Error("visualise", "expects a 3-channel (Fx, Fy, Fz) tactile image");
  // The RGB view is the tactile image itself: R = Fx, G = Fy, B = Fz.
  if (view == View::Rgb) return tactile;
  // Colormap: normal force (channel 2) through viridis. applyColorMap gives BGR; swap to RGB.
  Image out(tactile.width, tactile.height, 3);
  cv::Mat src(tactile.height, tactile.width, CV_8UC3, const_cast<uint8_t*>(tactile.data.data()));
  cv::Mat fz, bgr;
  cv::extractChannel(src, fz, 2);
  cv::applyColorMap(fz, bgr, cv::COLORMAP_VIRIDIS);
  cv::Mat rgb(tactile.height, tactile.width, CV_8UC3, out.data.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return out;
}

void write_png(const std::string& path, const Image& image) {
  if ((image.channels != 1 && image.channels != 3) || image.width < 1 || image.height < 1 ||
      image.data.size() != static_cast<size_t>(image.width) * image.height * image.channels)
    throw Error(path, "write_png expects a non-empty 1- or 3-channel image");
  cv::Mat src(image.height, image.width, CV_8UC(image.channels), const_cast<uint8_t*>(image.data.data()));
  cv::Mat bgr;
  if (image.channels == 3)
    cv::cvtColor(src, bgr, cv::COLOR_RGB2BGR);  // OpenCV writes BGR
  else
    bgr = src;
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw Error(path, "PNG encoding failed");
  // Atomic: a hidden temp file beside the target, fsync, rename (data/atomic_file.hpp); nothing
  // half-written is ever visible, and the temps of killed writers are removed by the next write.
  data::AtomicFile out(path);
  int fd = ::open(out.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw Error(path, "cannot open " + out.temp_path());
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  const bool ok = ::close(fd) == 0 && done == bytes.size();
  if (!ok) throw Error(path, "cannot write PNG");
  out.commit();
}

}  // namespace vtla::tactile
