// Pictures of tactile images for people, and PNG output.
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
  // Atomic: a temp file beside the target, fsync, rename; nothing half-written is ever visible.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path, "cannot create " + tmp);
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  bool ok = done == bytes.size() && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path, "cannot write PNG");
  }
}

}  // namespace vtla::tactile
