#include "lipcart/render/frame_renderer.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "lipcart/render/video.h"

namespace lipcart::render {
namespace {

constexpr uint8_t kBg[3] = {22, 24, 30};

// A track whose markers are the two lip contours on circles (outer radius 20 mm, inner 8 mm,
// in the x-y plane at z = 10), plus a forehead above and a point below and behind, over two frames;
// in frame 1 everything moves up by 5 mm.
MarkerTrack ContourTrack() {
  MarkerTrack t;
  t.rate_hz = 60000.0 / 1001.0;
  std::vector<std::array<double, 3>> pos;
  for (const auto* contour : {&OuterLipContour(), &InnerLipContour()}) {
    const double radius = contour == &OuterLipContour() ? 20.0 : 8.0;
    for (size_t i = 0; i < contour->size(); ++i) {
      const std::string& name = (*contour)[i];
      if (t.FindMarker(name) >= 0) continue;  // the corners are in both contours
      const double a = 2 * std::numbers::pi * static_cast<double>(i) / contour->size();
      t.marker_names.push_back(name);
      pos.push_back({radius * std::sin(a), radius * std::cos(a), 10.0});
    }
  }
  t.marker_names.push_back("Forehead");
  pos.push_back({0, 80, 0});
  t.marker_names.push_back("Back");
  pos.push_back({0, -30, -60});
  t.positions.resize(2, 3 * static_cast<Eigen::Index>(pos.size()));
  for (int f = 0; f < 2; ++f) {
    for (size_t m = 0; m < pos.size(); ++m) {
      for (int a = 0; a < 3; ++a)
        t.positions(f, 3 * m + a) = pos[m][a] + (f == 1 && a == 1 ? 5 : 0);
    }
  }
  return t;
}

bool IsBackground(const Image& img, double x, double y) {
  const uint8_t* p = img.Pixel(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
  return p[0] == kBg[0] && p[1] == kBg[1] && p[2] == kBg[2];
}

TEST(FrameRenderer, DrawsEachMarkerWhereTheFixedFramingPutsIt) {
  const MarkerTrack t = ContourTrack();
  auto r = FrameRenderer::Create(t);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  Image img;
  img.Resize(r->width(), r->height());
  EXPECT_EQ(img.width, 960);
  EXPECT_EQ(img.height, 480);
  r->Render(0, &img);
  const int fh = t.FindMarker("Forehead");
  const auto front = r->FrontPixel(t.positions(0, 3 * fh), t.positions(0, 3 * fh + 1));
  const auto side = r->SidePixel(t.positions(0, 3 * fh + 2), t.positions(0, 3 * fh + 1));
  const uint8_t* p = img.Pixel(static_cast<int>(front[0]), static_cast<int>(front[1]));
  EXPECT_EQ(p[0], 225);  // marker colour
  EXPECT_FALSE(IsBackground(img, side[0], side[1]));
  EXPECT_LT(front[0], 480);  // front view in the left panel
  EXPECT_GT(side[0], 480);   // side view in the right panel
  // Everything fits inside the panels with the margin, at the top of frame 1 too.
  EXPECT_GT(r->FrontPixel(0, 85)[1], 0.0);
  EXPECT_LT(r->FrontPixel(0, -20)[1], 480.0);
  // Frame 1 is 5 mm higher: the forehead's frame-0 spot is empty there (same framing).
  r->Render(1, &img);
  EXPECT_TRUE(IsBackground(img, front[0], front[1] + 0.0));
}

TEST(FrameRenderer, DrawsBothLipContoursClosed) {
  const MarkerTrack t = ContourTrack();
  auto r = FrameRenderer::Create(t);
  ASSERT_TRUE(r.ok());
  Image img;
  img.Resize(r->width(), r->height());
  r->Render(0, &img);
  for (const auto* contour : {&OuterLipContour(), &InnerLipContour()}) {
    // The closing segment: from the last marker back to the first.
    const int a = t.FindMarker(contour->back()), b = t.FindMarker(contour->front());
    const auto pa = r->FrontPixel(t.positions(0, 3 * a), t.positions(0, 3 * a + 1));
    const auto pb = r->FrontPixel(t.positions(0, 3 * b), t.positions(0, 3 * b + 1));
    const double mx = 0.5 * (pa[0] + pb[0]), my = 0.5 * (pa[1] + pb[1]);
    const uint8_t* p =
        img.Pixel(static_cast<int>(std::lround(mx)), static_cast<int>(std::lround(my)));
    EXPECT_GT(p[0], 200) << contour->front();  // red or orange line
    EXPECT_LT(p[2], 100) << contour->front();
  }
  // Inside the inner contour (the mouth opening) nothing is drawn.
  const auto centre = r->FrontPixel(0, 0);
  EXPECT_TRUE(IsBackground(img, centre[0], centre[1]));
}

TEST(FrameRenderer, RenderingReusesTheCallersBuffer) {
  const MarkerTrack t = ContourTrack();
  auto r = FrameRenderer::Create(t);
  ASSERT_TRUE(r.ok());
  Image img;
  img.Resize(r->width(), r->height());
  const uint8_t* data = img.rgb.data();
  r->Render(0, &img);
  r->Render(1, &img);
  EXPECT_EQ(img.rgb.data(), data);
  EXPECT_EQ(img.rgb.size(), 960u * 480u * 3u);
}

TEST(FrameRenderer, RejectsAMissingLipMarkerOddSizesAndAnEmptyTrack) {
  MarkerTrack t = ContourTrack();
  t.marker_names[0] = "Renamed";
  auto r = FrameRenderer::Create(t);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("'UpperLipCenter'"), std::string::npos)
      << r.status().message();
  RenderOptions lenient;
  lenient.require_lip_contours = false;
  EXPECT_TRUE(FrameRenderer::Create(t, lenient).ok());

  RenderOptions odd;
  odd.panel_width = 481;
  EXPECT_FALSE(FrameRenderer::Create(ContourTrack(), odd).ok());
  MarkerTrack empty;
  EXPECT_FALSE(FrameRenderer::Create(empty).ok());
  MarkerTrack nan = ContourTrack();
  nan.positions.setConstant(std::nan(""));
  EXPECT_FALSE(FrameRenderer::Create(nan).ok());
}

// An "ffmpeg" that never reads its input (hung): EncodeVideo gives up after the stall timeout
// and says why, instead of blocking on the pipe.
TEST(EncodeVideo, GivesUpOnAnEncoderThatReadsNothing) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(LIPCART_TEST_WORK_DIR) / "hung-ffmpeg";
  fs::create_directories(dir);
  const fs::path fake = dir / "ffmpeg", wav = dir / "audio.wav";
  std::ofstream(fake) << "#!/bin/sh\nexec sleep 60\n";
  ::chmod(fake.c_str(), 0755);
  std::ofstream(wav) << "not read";
  VideoOptions options;
  options.ffmpeg = fake.string();
  options.stall_timeout_s = 0.5;
  const Status s = EncodeVideo(ContourTrack(), wav, dir / "out.mp4", options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError) << s.ToString();
  EXPECT_NE(s.message().find("read nothing for"), std::string::npos) << s.ToString();
}

}  // namespace
}  // namespace lipcart::render
