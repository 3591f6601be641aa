// Draws one frame of a marker track into an RGB image: the face from the front (x right =
// the speaker's left, y up) in the left panel and from the side (z forward to the right,
// y up) in the right panel, like figure 1 of the paper. Markers are dots; the outer and the
// inner lip contours are closed polylines through the lip markers of the reference speaker
// (docs/reference-speaker.md). A bar along the bottom shows the time.
//
// The framing (scale and centre, the same scale for both panels) is fixed for the whole
// track from its bounding box, so the face does not jump between frames.
//
// Thread safety: a FrameRenderer is immutable after Create; Render may run on any thread.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/status.h"

namespace lipcart::render {

struct RenderOptions {
  int panel_width = 480;   // pixels; the image is two panels wide
  int panel_height = 480;  // pixels
  double margin = 0.08;    // fraction of a panel left empty around the face
  int marker_radius = 3;   // pixels
  int line_width = 2;      // pixels, lip contours
  // When true, Create fails unless every lip contour marker is in the track.
  bool require_lip_contours = true;
};

// An RGB24 image, row-major, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  void Resize(int w, int h) {
    width = w;
    height = h;
    rgb.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 3, 0);
  }
  const uint8_t* Pixel(int x, int y) const {
    return &rgb[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3];
  }
};

// The closed lip contours, as marker names in drawing order (the last joins the first).
const std::vector<std::string>& OuterLipContour();
const std::vector<std::string>& InnerLipContour();

class FrameRenderer {
 public:
  // Errors: an empty track, a panel size that is not even and at least 64 px (H.264 with
  // yuv420p needs even sizes), no finite sample, or a missing lip marker (named).
  static Result<FrameRenderer> Create(const MarkerTrack& track, const RenderOptions& options = {});

  int width() const { return 2 * options_.panel_width; }
  int height() const { return options_.panel_height; }

  // Draws frame `frame` (0 <= frame < track frames) into `out`, which must already be
  // width() x height() (Image::Resize). Allocates nothing.
  void Render(int frame, Image* out) const;

  // Pixel position of a point in the front or the side panel (for tests).
  std::array<double, 2> FrontPixel(double x, double y) const;
  std::array<double, 2> SidePixel(double z, double y) const;

 private:
  FrameRenderer(const MarkerTrack& track, const RenderOptions& options)
      : track_(track), options_(options) {}

  MarkerTrack track_;  // a copy: a few hundred KB for a sentence
  RenderOptions options_;
  double scale_ = 1.0;  // pixels per mm
  double centre_x_ = 0, centre_y_ = 0, centre_z_ = 0;
  std::vector<int> outer_, inner_;  // marker indices of the contours (empty when absent)
};

}  // namespace lipcart::render
