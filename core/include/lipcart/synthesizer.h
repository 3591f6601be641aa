// Synthesis: timed phones -> targets -> Catmull-Rom splines -> inverse KLT -> frames.
//
// Thread safety: a Synthesizer is immutable and may be shared by any number of threads.
// A SynthesisStream belongs to one caller at a time.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "lipcart/marker_track.h"
#include "lipcart/model.h"
#include "lipcart/spline.h"
#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart {

struct TimedPhone {
  PhoneId phone = 0;
  Ticks start = 0;  // 100 ns
  Ticks end = 0;    // 100 ns, > start
};

// Phone times beyond this are rejected (about 27 hours), so no arithmetic can overflow.
inline constexpr Ticks kMaxPhoneTime = 1'000'000'000'000;

struct SynthesisOptions {
  Interpolation interpolation = Interpolation::kCatmullRom;
  // Depth at which tree walks stop; 0 gives the context-free per-phone mean.
  int max_tree_depth = 1 << 30;
  // Targets are placed at start + r * duration with r clamped to this range, so consecutive
  // knots are always strictly increasing in time.
  double min_relative_time = 0.02;
  double max_relative_time = 0.98;
  // Silences longer than this (s) get their target twice, `silence_hold_margin_s` after
  // the start and before the end, so the face rests instead of drifting (paper, 7f).
  // 0 disables it (one target per phone, as in the paper).
  double silence_hold_min_s = 0.0;
  double silence_hold_margin_s = 0.12;
  // Multiplies every target's KLT coefficients: > 1 counters the under-articulation that
  // averaging causes (paper, 7e). 1 is the paper's method.
  double articulation_gain = 1.0;
  // Output frame rate; the model's rate when unset.
  std::optional<FrameRate> output_rate;
  // Marker indices to output, in this order; all markers when empty.
  std::vector<int> markers;
  // Whole-sequence synthesis (SynthesizeFrames, SynthesizeTrack) holds every frame in
  // memory, so it refuses utterances longer than this (ResourceExhausted). 1e6 frames is
  // 4.6 hours at 59.94 Hz, 700 MB at 174 floats. Streams have no such limit.
  int64_t max_whole_sequence_frames = 1'000'000;
};

// The read-only, shareable part of synthesis: the model and its float copy of the KLT.
class Synthesizer {
 public:
  // `model` must have passed Model::Validate (ReadModelFile and Train guarantee it).
  explicit Synthesizer(std::shared_ptr<const Model> model);

  const Model& model() const { return *model_; }
  const Eigen::MatrixXf& basis() const { return basis_; }  // D x K
  const Eigen::VectorXf& mean() const { return mean_; }    // D

 private:
  std::shared_ptr<const Model> model_;
  Eigen::MatrixXf basis_;
  Eigen::VectorXf mean_;
};

// Incremental synthesis of one utterance. Push phones in time order as they arrive, pull
// each frame once it can no longer change, and Finish when the input ends. The frames are
// bit-identical to synthesizing the whole sequence at once. A frame inside the spline
// segment between targets i and i+1 is final once target i+2 exists; target k exists once
// phone k+1 (its right context) has been pushed. Memory stays bounded for any length as
// long as the caller keeps pulling frames; unpulled frames' knots are kept.
class SynthesisStream {
 public:
  static Result<std::unique_ptr<SynthesisStream>> Create(
      std::shared_ptr<const Synthesizer> synthesizer, const SynthesisOptions& options = {});

  // Errors name the phone's index in this stream: unknown phone id, negative or too large
  // times, end <= start, or a start that is not the previous phone's end (unsorted,
  // overlapping or with a gap). A rejected phone leaves the stream unchanged.
  Status Push(const TimedPhone& phone);
  // As above, looking the label up in the model's phone set (after NormalizePhoneLabel).
  Status Push(std::string_view label, Ticks start, Ticks end);
  // Ends the input. Fails if no phone was pushed.
  Status Finish();

  // Frames that Next() can return now.
  int64_t FramesReady() const { return ready_ - next_frame_; }
  // Writes frame_dims() floats (mm) of the next final frame and returns true, or returns
  // false if no frame is final yet. Allocates nothing.
  bool Next(float* out);

  int frame_dims() const { return static_cast<int>(mean_->size()); }
  int64_t next_frame_index() const { return next_frame_; }
  FrameRate rate() const { return rate_; }
  int64_t phones_pushed() const { return phones_pushed_; }
  bool finished() const { return finished_; }
  bool done() const { return finished_ && next_frame_ == ready_; }
  // Total frames of the utterance, known after Finish: floor(end * rate) + 1.
  int64_t total_frames() const { return finished_ ? ready_ : -1; }

 private:
  SynthesisStream(std::shared_ptr<const Synthesizer> synthesizer, const SynthesisOptions& options);
  void AddKnots(const TimedPhone& phone, PhoneId left, PhoneId right);
  void UpdateReady();

  std::shared_ptr<const Synthesizer> synth_;
  SynthesisOptions options_;
  FrameRate rate_;
  int dims_ = 0;  // K
  // Output projection: the shared one, or a subset copy when markers were selected.
  Eigen::MatrixXf subset_basis_;
  Eigen::VectorXf subset_mean_;
  const Eigen::MatrixXf* basis_ = nullptr;
  const Eigen::VectorXf* mean_ = nullptr;

  std::optional<TimedPhone> pending_;  // pushed, waiting for its right context
  PhoneId previous_phone_;             // left context of pending_
  Ticks last_end_ = 0;
  int64_t phones_pushed_ = 0;
  bool finished_ = false;

  std::vector<double> knot_times_;  // seconds, strictly increasing
  std::vector<float> knot_values_;  // K per knot
  std::vector<uint8_t> knot_flat_;  // 1 for the zero-tangent knots of a silence hold
  size_t segment_hint_ = 0;
  int64_t next_frame_ = 0;
  int64_t ready_ = 0;  // frames [0, ready_) are final
  Eigen::VectorXf coefficients_;
};

// Whole-sequence synthesis through a SynthesisStream. Returns frames x frame_dims floats,
// row-major, or the first error with its phone index.
Result<std::vector<float>> SynthesizeFrames(std::shared_ptr<const Synthesizer> synthesizer,
                                            const std::vector<TimedPhone>& phones,
                                            const SynthesisOptions& options = {});

// The same as a MarkerTrack (for the TRC and CSV writers).
Result<MarkerTrack> SynthesizeTrack(std::shared_ptr<const Synthesizer> synthesizer,
                                    const std::vector<TimedPhone>& phones,
                                    const SynthesisOptions& options = {});

}  // namespace lipcart
