#include "lipcart/render/frame_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lipcart::render {
namespace {

struct Rgb {
  uint8_t r, g, b;
};
constexpr Rgb kBackground{22, 24, 30};
constexpr Rgb kDivider{70, 72, 84};
constexpr Rgb kMarker{225, 225, 225};
constexpr Rgb kOuterLip{235, 80, 80};
constexpr Rgb kInnerLip{250, 175, 60};
constexpr Rgb kTimeBar{90, 140, 225};

void Put(Image* img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
  uint8_t* p = &img->rgb[(static_cast<size_t>(y) * static_cast<size_t>(img->width) +
                          static_cast<size_t>(x)) *
                         3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void FillRect(Image* img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(img->height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img->width, x1); ++x) Put(img, x, y, c);
  }
}

void FillDisc(Image* img, double cx, double cy, int radius, Rgb c) {
  const int x0 = static_cast<int>(std::floor(cx - radius)),
            x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)),
            y1 = static_cast<int>(std::ceil(cy + radius));
  const double r2 = (radius + 0.5) * (radius + 0.5);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x - cx, dy = y - cy;
      if (dx * dx + dy * dy <= r2) Put(img, x, y, c);
    }
  }
}

// A line of `width` pixels: square stamps along a DDA walk (one per pixel step).
void DrawLine(Image* img, double xa, double ya, double xb, double yb, int width, Rgb c) {
  const int steps =
      std::max(1, static_cast<int>(std::ceil(std::max(std::abs(xb - xa), std::abs(yb - ya)))));
  const int lo = -(width - 1) / 2, hi = width / 2;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int x = static_cast<int>(std::lround(xa + t * (xb - xa)));
    const int y = static_cast<int>(std::lround(ya + t * (yb - ya)));
    for (int dy = lo; dy <= hi; ++dy)
      for (int dx = lo; dx <= hi; ++dx) Put(img, x + dx, y + dy, c);
  }
}

bool AllFinite(const MarkerTrack& t, int frame, int m) {
  return std::isfinite(t.positions(frame, 3 * m)) && std::isfinite(t.positions(frame, 3 * m + 1)) &&
         std::isfinite(t.positions(frame, 3 * m + 2));
}

}  // namespace

const std::vector<std::string>& OuterLipContour() {
  // Around the outer vermilion: upper midline, across to the speaker's left corner, along
  // the lower lip to the right corner and back along the upper lip.
  static const std::vector<std::string> k = {
      "UpperLipCenter",  "UpperLipOuter1L", "UpperLipOuter2L", "LipCornerL",
      "LowerLipOuter2L", "LowerLipOuter1L", "LowerLipCenter",  "LowerLipOuter1R",
      "LowerLipOuter2R", "LipCornerR",      "UpperLipOuter2R", "UpperLipOuter1R"};
  return k;
}

const std::vector<std::string>& InnerLipContour() {
  // The lip opening; it shares the corners with the outer contour.
  static const std::vector<std::string> k = {
      "UpperLipInnerCenter", "UpperLipInner1L", "UpperLipInner2L",     "LipCornerL",
      "LowerLipInner2L",     "LowerLipInner1L", "LowerLipInnerCenter", "LowerLipInner1R",
      "LowerLipInner2R",     "LipCornerR",      "UpperLipInner2R",     "UpperLipInner1R"};
  return k;
}

Result<FrameRenderer> FrameRenderer::Create(const MarkerTrack& track,
                                            const RenderOptions& options) {
  if (track.num_frames() == 0 || track.num_markers() == 0) {
    return InvalidArgumentError("render: the track has no frames or no markers");
  }
  if (track.positions.cols() != 3 * track.num_markers()) {
    return InvalidArgumentError("render: the track has " + std::to_string(track.positions.cols()) +
                                " columns for " + std::to_string(track.num_markers()) + " markers");
  }
  for (int v : {options.panel_width, options.panel_height}) {
    if (v < 64 || v > 4096 || v % 2 != 0) {
      return InvalidArgumentError("render: panel size " + std::to_string(v) +
                                  " px must be even and within 64..4096");
    }
  }
  if (!(options.margin >= 0.0 && options.margin < 0.45)) {
    return InvalidArgumentError("render: margin must be within [0, 0.45)");
  }
  FrameRenderer r(track, options);
  for (auto [names, out] :
       {std::pair{&OuterLipContour(), &r.outer_}, std::pair{&InnerLipContour(), &r.inner_}}) {
    for (const auto& name : *names) {
      const int m = track.FindMarker(name);
      if (m < 0) {
        if (options.require_lip_contours) {
          return NotFoundError("render: lip contour marker '" + name + "' is not in the track");
        }
        out->clear();
        break;
      }
      out->push_back(m);
    }
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (int f = 0; f < track.num_frames(); ++f) {
    for (int m = 0; m < track.num_markers(); ++m) {
      if (!AllFinite(track, f, m)) continue;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], track.positions(f, 3 * m + a));
        hi[a] = std::max(hi[a], track.positions(f, 3 * m + a));
      }
    }
  }
  if (!(lo[0] <= hi[0])) return InvalidArgumentError("render: the track has no finite sample");
  const double usable_w = options.panel_width * (1.0 - 2.0 * options.margin);
  const double usable_h = options.panel_height * (1.0 - 2.0 * options.margin);
  const double span_x = std::max(hi[0] - lo[0], 1.0), span_y = std::max(hi[1] - lo[1], 1.0),
               span_z = std::max(hi[2] - lo[2], 1.0);
  // One scale for both views, so a millimetre is as long in the profile as in the front.
  r.scale_ = std::min({usable_w / span_x, usable_h / span_y, usable_w / span_z});
  r.centre_x_ = 0.5 * (lo[0] + hi[0]);
  r.centre_y_ = 0.5 * (lo[1] + hi[1]);
  r.centre_z_ = 0.5 * (lo[2] + hi[2]);
  return r;
}

std::array<double, 2> FrameRenderer::FrontPixel(double x, double y) const {
  return {0.5 * options_.panel_width + (x - centre_x_) * scale_,
          0.5 * options_.panel_height - (y - centre_y_) * scale_};
}

std::array<double, 2> FrameRenderer::SidePixel(double z, double y) const {
  return {1.5 * options_.panel_width + (z - centre_z_) * scale_,
          0.5 * options_.panel_height - (y - centre_y_) * scale_};
}

void FrameRenderer::Render(int frame, Image* out) const {
  const uint8_t bg[3] = {kBackground.r, kBackground.g, kBackground.b};
  for (size_t i = 0; i < out->rgb.size(); i += 3) std::copy(bg, bg + 3, &out->rgb[i]);
  FillRect(out, options_.panel_width - 1, 0, options_.panel_width + 1, out->height, kDivider);
  const auto& p = track_.positions;
  auto front = [&](int m) { return FrontPixel(p(frame, 3 * m), p(frame, 3 * m + 1)); };
  auto side = [&](int m) { return SidePixel(p(frame, 3 * m + 2), p(frame, 3 * m + 1)); };
  for (const auto* contour : {&outer_, &inner_}) {
    const Rgb colour = contour == &outer_ ? kOuterLip : kInnerLip;
    const size_t n = contour->size();
    for (size_t i = 0; i < n; ++i) {
      const int a = (*contour)[i], b = (*contour)[(i + 1) % n];  // closed: last joins first
      if (!AllFinite(track_, frame, a) || !AllFinite(track_, frame, b)) continue;
      for (auto view : {0, 1}) {
        const auto pa = view == 0 ? front(a) : side(a);
        const auto pb = view == 0 ? front(b) : side(b);
        DrawLine(out, pa[0], pa[1], pb[0], pb[1], options_.line_width, colour);
      }
    }
  }
  for (int m = 0; m < track_.num_markers(); ++m) {
    if (!AllFinite(track_, frame, m)) continue;
    const auto f = front(m), s = side(m);
    FillDisc(out, f[0], f[1], options_.marker_radius, kMarker);
    FillDisc(out, s[0], s[1], options_.marker_radius, kMarker);
  }
  // Time bar: the fraction of the track already played.
  const int frames = track_.num_frames();
  const int bar =
      frames > 1
          ? static_cast<int>(std::lround(static_cast<double>(frame) / (frames - 1) * out->width))
          : out->width;
  FillRect(out, 0, out->height - 4, bar, out->height, kTimeBar);
}

}  // namespace lipcart::render
