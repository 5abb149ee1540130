// The tactile image recipe with hand-computed bytes: fixed and per-frame max-min normalisation,
// the stitched layout, the resize (checked against cv::resize), and the visualisation.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tactile_test_util.hpp"
#include "vtla/core/error.hpp"

using namespace vtla::tactile;
using vtla::tactile::test::layout_from_yaml;
using vtla::tactile::test::one_pad_2x2;

namespace {

// The known pattern on a 2 x 2 pad (taxels row-major): N.
TactileFrame pattern() { return {{{{0.0, 0.0, 0.0}, {1.0, -1.0, 2.0}, {-2.0, 0.5, 4.0}, {0.5, 0.0, 1.0}}}}; }

std::vector<int> channel(const Image& img, int ch) {
  std::vector<int> v;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c) v.push_back(img.at(r, c, ch));
  return v;
}

}  // namespace

TEST(TactileImage, FixedNormalisationHandComputed) {
  // Fixed ranges are the sensor's: Fx, Fy [-12.8, 12.7] N -> (f + 12.8) / 25.5 * 255 = 10 f + 128;
  // Fz [0, 25.5] N -> 10 f. So 1 N of shear is 10 grey levels, zero shear is 128.
  Image img = stitch(one_pad_2x2(), pattern(), NormMode::Fixed);
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 2);
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(channel(img, 0), (std::vector<int>{128, 138, 108, 133}));
  EXPECT_EQ(channel(img, 1), (std::vector<int>{128, 118, 133, 128}));
  EXPECT_EQ(channel(img, 2), (std::vector<int>{0, 20, 40, 10}));
}

TEST(TactileImage, PerFrameNormalisationHandComputed) {
  // Per frame: Fx in [-2, 1]: 0 -> 2/3*255 = 170, 1 -> 255, -2 -> 0, 0.5 -> 212.5 -> 213 (half up).
  // Fy in [-1, 0.5]: 0 -> 170, -1 -> 0, 0.5 -> 255. Fz in [0, 4]: 2 -> 127.5 -> 128, 1 -> 63.75 -> 64.
  Image img = stitch(one_pad_2x2(), pattern(), NormMode::PerFrame);
  EXPECT_EQ(channel(img, 0), (std::vector<int>{170, 255, 0, 213}));
  EXPECT_EQ(channel(img, 1), (std::vector<int>{170, 0, 255, 170}));
  EXPECT_EQ(channel(img, 2), (std::vector<int>{0, 128, 255, 64}));
}

TEST(TactileImage, PerFrameConstantChannelIsZero) {
  TactileFrame f{{{{0.7, 0.3, 5.0}, {0.7, 0.3, 5.0}, {0.7, 0.3, 5.0}, {0.7, -0.3, 5.0}}}};
  Image img = stitch(one_pad_2x2(), f, NormMode::PerFrame);
  EXPECT_EQ(channel(img, 0), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(channel(img, 1), (std::vector<int>{255, 255, 255, 0}));
  EXPECT_EQ(channel(img, 2), (std::vector<int>{0, 0, 0, 0}));
}

TEST(TactileImage, FixedModeOfQuantisedForcesIsAByteShift) {
  // With the Paxini ranges, fixed normalisation of a quantised reading q is exactly q + 128 (shear)
  // and q (normal): no information is lost between the wire format and the image.
  SensorModel m;
  TactileLayout L = one_pad_2x2();
  for (int q = -128; q <= 127; ++q) {
    TactileFrame f = L.zero_frame();
    f.pads[0][0] = m.dequantise({q, -q - 1, q + 128});
    Image img = stitch(L, f, NormMode::Fixed);
    ASSERT_EQ(img.at(0, 0, 0), q + 128) << q;
    ASSERT_EQ(img.at(0, 0, 1), -q - 1 + 128) << q;
    ASSERT_EQ(img.at(0, 0, 2), q + 128) << q;
  }
  // Beyond the range (unquantised input) clamps.
  EXPECT_EQ(normalise_value(30.0, {0.0, 25.5}), 255);
  EXPECT_EQ(normalise_value(-1.0, {0.0, 25.5}), 0);
}

TEST(TactileImage, StitchPlacesEachPadAtItsOffset) {
  TactileLayout L = layout_from_yaml(
      "name: two\ncanvas: [3, 5]\npads:\n"
      "  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n"
      "  - {name: b, grid: [2, 2], pitch_mm: 3, at: [1, 3]}\n");
  ASSERT_EQ(L.canvas_rows, 3);
  ASSERT_EQ(L.canvas_cols, 5);
  TactileFrame f = L.zero_frame();
  for (int t = 0; t < 4; ++t) {
    f.pads[0][t].fz = 0.1 * (t + 1);   // a: Fz bytes 1..4
    f.pads[1][t].fz = 0.1 * (t + 11);  // b: Fz bytes 11..14
  }
  f.pads[1][3].fx = -12.8;  // b's last taxel: Fx byte 0
  Image img = stitch(L, f, NormMode::Fixed);
  ASSERT_EQ(img.width, 5);
  ASSERT_EQ(img.height, 3);
  // Expected Fz bytes; 0 = a canvas cell no pad covers (zero force: Fx = Fy = 128, Fz = 0).
  const int fz[3][5] = {{1, 2, 0, 0, 0}, {3, 4, 0, 11, 12}, {0, 0, 0, 13, 14}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 5; ++c) {
      EXPECT_EQ(img.at(r, c, 2), fz[r][c]) << r << "," << c;
      EXPECT_EQ(img.at(r, c, 1), 128) << r << "," << c;
      EXPECT_EQ(img.at(r, c, 0), (r == 2 && c == 4) ? 0 : 128) << r << "," << c;
    }
  // Per frame, the range spans both pads (and the gaps read as zero force under it).
  Image pf = stitch(L, f, NormMode::PerFrame);
  EXPECT_EQ(pf.at(0, 0, 2), 0);    // 0.1 N is the frame's min
  EXPECT_EQ(pf.at(2, 4, 2), 255);  // 1.4 N its max
  EXPECT_EQ(pf.at(0, 4, 2), 0);    // zero force clamps to the min
}

TEST(TactileImage, GripperLayoutIsSideBySide) {
  TactileLayout L = TactileLayout::load(VTLA_SOURCE_DIR "/configs/sensors/paxini_gripper.yaml");
  ASSERT_EQ(L.canvas_rows, 9);
  ASSERT_EQ(L.canvas_cols, 12);
  TactileFrame f = L.zero_frame();
  f.pads[0][7].fz = 1.0;   // left pad, row 1, col 1
  f.pads[1][53].fz = 2.0;  // right pad, last taxel: row 8, col 5 -> canvas col 11
  Image img = stitch(L, f, NormMode::Fixed);
  EXPECT_EQ(img.at(1, 1, 2), 10);
  EXPECT_EQ(img.at(8, 11, 2), 20);
  int nonzero = 0;
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 12; ++c) nonzero += img.at(r, c, 2) != 0;
  EXPECT_EQ(nonzero, 2);
}

TEST(TactileImage, FrameShapeAndFinitenessAreChecked) {
  TactileLayout L = one_pad_2x2();
  TactileFrame f = pattern();
  f.pads[0].pop_back();
  EXPECT_THROW(stitch(L, f, NormMode::Fixed), vtla::Error);
  f = pattern();
  f.pads[0][2].fz = INFINITY;
  try {
    stitch(L, f, NormMode::PerFrame);
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("pad 'p' taxel 2: fz is not finite"), std::string::npos) << e.what();
  }
}

TEST(TactileResize, ConstantImageStaysConstant) {
  Image img(12, 9, 3);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8_t>(i % 3 == 0 ? 77 : i % 3 == 1 ? 128 : 3);
  for (Interp in : {Interp::Area, Interp::Linear}) {
    Image out = resize(img, 224, 224, in);
    ASSERT_EQ(out.width, 224);
    ASSERT_EQ(out.height, 224);
    for (int r = 0; r < 224; ++r)
      for (int c = 0; c < 224; ++c) {
        ASSERT_EQ(out.at(r, c, 0), 77);
        ASSERT_EQ(out.at(r, c, 1), 128);
        ASSERT_EQ(out.at(r, c, 2), 3);
      }
  }
}

TEST(TactileResize, TwoByOneToFourByTwoHandComputed) {
  // One row [0, 100] (width 2) to width 4, height 2. Linear samples source x = (x + 0.5) / 2 - 0.5
  // = -0.25, 0.25, 0.75, 1.25, clamped at the borders: 0, 25, 75, 100. Area upscaling by an integer
  // factor replicates each pixel: 0, 0, 100, 100.
  Image img(2, 1, 3);
  for (int ch = 0; ch < 3; ++ch) img.at(0, 0, ch) = 0, img.at(0, 1, ch) = 100;
  Image lin = resize(img, 4, 2, Interp::Linear), area = resize(img, 4, 2, Interp::Area);
  for (int r = 0; r < 2; ++r)
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_EQ(lin.at(r, 0, ch), 0);
      EXPECT_EQ(lin.at(r, 1, ch), 25);
      EXPECT_EQ(lin.at(r, 2, ch), 75);
      EXPECT_EQ(lin.at(r, 3, ch), 100);
      EXPECT_EQ(area.at(r, 0, ch), 0);
      EXPECT_EQ(area.at(r, 1, ch), 0);
      EXPECT_EQ(area.at(r, 2, ch), 100);
      EXPECT_EQ(area.at(r, 3, ch), 100);
    }
}

TEST(TactileResize, MatchesCvResize) {
  std::mt19937 rng(3);
  Image img(12, 9, 3);
  for (auto& b : img.data) b = static_cast<uint8_t>(rng() & 255);
  cv::Mat src(9, 12, CV_8UC3, img.data.data());
  for (auto [in, flag] : {std::pair{Interp::Area, cv::INTER_AREA}, std::pair{Interp::Linear, cv::INTER_LINEAR}}) {
    for (int size : {224, 7}) {
      cv::Mat ref;
      cv::resize(src, ref, cv::Size(size, size), 0, 0, flag);
      Image out = resize(img, size, size, in);
      ASSERT_EQ(0, std::memcmp(out.data.data(), ref.data, out.data.size())) << interp_name(in) << " " << size;
    }
  }
}

TEST(TactileImage, TactileImageIsStitchThenResize) {
  TactileLayout L = TactileLayout::load(VTLA_SOURCE_DIR "/configs/sensors/paxini_hand.yaml");
  ImageOptions opt = default_options(L);
  EXPECT_EQ(opt.size, 224);
  EXPECT_EQ(opt.mode, NormMode::Fixed);
  EXPECT_EQ(opt.interpolation, Interp::Area);
  TactileFrame f = L.zero_frame();
  for (size_t p = 0; p < f.pads.size(); ++p)
    for (size_t t = 0; t < f.pads[p].size(); ++t) f.pads[p][t] = {0.1 * (t % 7) - 0.3, 0.2, 0.1 * p};
  Image img = tactile_image(L, f, opt);
  EXPECT_EQ(img.width, 224);
  EXPECT_EQ(img.height, 224);
  EXPECT_EQ(img.data, resize(stitch(L, f, NormMode::Fixed), 224, 224, Interp::Area).data);
  opt.mode = NormMode::PerFrame, opt.size = 32, opt.interpolation = Interp::Linear;
  EXPECT_EQ(tactile_image(L, f, opt).data, resize(stitch(L, f, NormMode::PerFrame), 32, 32, Interp::Linear).data);
}

TEST(TactileVisualise, ColormapAndPng) {
  Image img = stitch(one_pad_2x2(), pattern(), NormMode::Fixed);
  Image rgb = visualise(img, View::Rgb);
  EXPECT_EQ(rgb.data, img.data);
  Image cm = visualise(img, View::Colormap);
  ASSERT_EQ(cm.channels, 3);
  // Fz = 0 is viridis' dark purple end (R 68, G 1, B 84), whatever the shear.
  EXPECT_NEAR(cm.at(0, 0, 0), 68, 2);
  EXPECT_NEAR(cm.at(0, 0, 1), 1, 2);
  EXPECT_NEAR(cm.at(0, 0, 2), 84, 2);
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("vtla_tactile_png_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string png = (dir / "t.png").string();
  write_png(png, cm);
  cv::Mat back = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 2);
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0)[2], cm.at(0, 0, 0));  // imread gives BGR
  EXPECT_THROW(write_png((dir / "no" / "dir.png").string(), cm), vtla::Error);
  fs::remove_all(dir);
}
