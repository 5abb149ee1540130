// metrics.csv rows and the loss curve (metrics_log.hpp).
#include "vtla/train/metrics_log.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "vtla/core/error.hpp"
#include "vtla/eval/metrics.hpp"

namespace vtla::train {

namespace {

const std::string kHeader = "step,epoch,loss,val_loss,lr,grad_norm,samples_per_s,data_wait_fraction,eval_success_rate";
// Before in-training evaluation: the same columns without the last (a resume keeps reading it).
const std::string kHeaderV1 = "step,epoch,loss,val_loss,lr,grad_norm,samples_per_s,data_wait_fraction";

}  // namespace

MetricsLog::MetricsLog(std::string csv_path, int64_t keep_through_step, std::vector<std::string> extra_columns)
    : path_(std::move(csv_path)), extra_columns_(std::move(extra_columns)) {
  if (keep_through_step < 0) return;
  std::ifstream in(path_);
  if (!in) return;
  std::string line;
  std::getline(in, line);
  const bool v1 = extra_columns_.empty() && line == kHeaderV1;
  if (line != header() && !v1) throw Error(path_, "is not a metrics.csv of this run (header '" + line + "', expected '" + header() + "')");
  const size_t n = 9 + extra_columns_.size();
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();  // getline drops a trailing empty field
    if (f.size() != n && !(v1 && f.size() == 8)) continue;  // a torn line cannot happen (atomic rewrites); skip anything odd
    MetricsRow r;
    r.step = std::stoll(f[0]), r.epoch = std::stoll(f[1]), r.loss = std::stod(f[2]);
    r.val_loss = f[3].empty() ? -1 : std::stod(f[3]);
    r.lr = std::stod(f[4]), r.grad_norm = std::stod(f[5]), r.samples_per_s = std::stod(f[6]), r.data_wait_fraction = std::stod(f[7]);
    r.eval_success_rate = f.size() >= 9 && !f[8].empty() ? std::stod(f[8]) : -1;
    for (size_t i = 9; i < f.size(); ++i) r.extra.push_back(f[i].empty() ? std::nan("") : std::stod(f[i]));
    if (r.step <= keep_through_step) rows_.push_back(r);
  }
}

std::string MetricsLog::header() const {
  std::string h = kHeader;
  for (const auto& c : extra_columns_) h += "," + c;
  return h;
}

void MetricsLog::append(const MetricsRow& row) {
  rows_.push_back(row);
  write();
}

void MetricsLog::write() const {
  std::ostringstream os;
  os.precision(9);
  os << header() << "\n";
  for (const MetricsRow& r : rows_) {
    os << r.step << ',' << r.epoch << ',' << r.loss << ',';
    if (r.val_loss >= 0) os << r.val_loss;
    os << ',' << r.lr << ',' << r.grad_norm << ',' << r.samples_per_s << ',' << r.data_wait_fraction << ',';
    if (r.eval_success_rate >= 0) os << r.eval_success_rate;
    for (size_t i = 0; i < extra_columns_.size(); ++i) {
      os << ',';
      if (i < r.extra.size() && std::isfinite(r.extra[i])) os << r.extra[i];
    }
    os << "\n";
  }
  eval::write_text_atomic(path_, os.str());
}

void MetricsLog::plot(const std::string& png_path) const {
  const int W = 720, H = 360, left = 70, right = 20, top = 30, bottom = 45;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<std::pair<double, double>> train, val;
  for (const MetricsRow& r : rows_) {
    if (r.loss > 0 && std::isfinite(r.loss)) train.emplace_back(static_cast<double>(r.step), std::log10(r.loss));
    if (r.val_loss > 0 && std::isfinite(r.val_loss)) val.emplace_back(static_cast<double>(r.step), std::log10(r.val_loss));
  }
  cv::putText(img, "loss (log10) vs step: train (blue), validation (red)", {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::rectangle(img, {left, top}, {W - right, H - bottom}, {0, 0, 0}, 1);
  if (!train.empty()) {
    double x0 = train.front().first, x1 = train.front().first, y0 = train.front().second, y1 = y0;
    for (const auto* s : {&train, &val})
      for (const auto& [x, y] : *s) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 - y0 < 1e-6) y0 -= 0.5, y1 += 0.5;
    auto to_px = [&](double x, double y) {
      return cv::Point(left + static_cast<int>((x - x0) / (x1 - x0) * (W - left - right)),
                       H - bottom - static_cast<int>((y - y0) / (y1 - y0) * (H - top - bottom)));
    };
    for (int k = 0; k <= 4; ++k) {
      const double y = y0 + (y1 - y0) * k / 4, x = x0 + (x1 - x0) * k / 4;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", std::pow(10.0, y));
      cv::putText(img, buf, {5, to_px(x0, y).y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
      std::snprintf(buf, sizeof buf, "%.0f", x);
      cv::putText(img, buf, {to_px(x, y0).x - 10, H - bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    }
    const std::pair<const std::vector<std::pair<double, double>>*, cv::Scalar> lines[] = {{&train, {200, 80, 30}}, {&val, {40, 40, 220}}};
    for (const auto& [s, colour] : lines)
      for (size_t i = 1; i < s->size(); ++i)
        cv::line(img, to_px((*s)[i - 1].first, (*s)[i - 1].second), to_px((*s)[i].first, (*s)[i].second), colour, 2, cv::LINE_AA);
    if (val.size() == 1) cv::circle(img, to_px(val[0].first, val[0].second), 3, {40, 40, 220}, -1);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw Error(png_path, "PNG encoding failed");
  eval::write_text_atomic(png_path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace vtla::train
