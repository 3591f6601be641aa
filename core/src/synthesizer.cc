#include "lipcart/synthesizer.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lipcart {
namespace {

std::string Seconds(Ticks t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7f s", TicksToSeconds(t));
  return buf;
}

// Knots are erased from the front once this many are no longer needed, so a stream of
// any length keeps bounded memory while erasing rarely.
constexpr size_t kCompactAfter = 256;

}  // namespace

Synthesizer::Synthesizer(std::shared_ptr<const Model> model) : model_(std::move(model)) {
  basis_ = model_->klt.basis.cast<float>();
  mean_ = model_->klt.mean.cast<float>();
}

SynthesisStream::SynthesisStream(std::shared_ptr<const Synthesizer> synthesizer,
                                 const SynthesisOptions& options)
    : synth_(std::move(synthesizer)), options_(options) {
  const Model& model = synth_->model();
  rate_ = options_.output_rate.value_or(model.frame_rate);
  dims_ = model.dims();
  previous_phone_ = model.phones.silence();
  if (options_.markers.empty()) {
    basis_ = &synth_->basis();
    mean_ = &synth_->mean();
  } else {
    const auto rows = static_cast<Eigen::Index>(options_.markers.size() * 3);
    subset_basis_.resize(rows, dims_);
    subset_mean_.resize(rows);
    for (size_t i = 0; i < options_.markers.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        const auto dst = static_cast<Eigen::Index>(3 * i + static_cast<size_t>(a));
        const Eigen::Index src = 3 * options_.markers[i] + a;
        subset_basis_.row(dst) = synth_->basis().row(src);
        subset_mean_(dst) = synth_->mean()(src);
      }
    }
    basis_ = &subset_basis_;
    mean_ = &subset_mean_;
  }
  coefficients_.resize(dims_);
  knot_times_.reserve(2 * kCompactAfter + 8);
  knot_flat_.reserve(2 * kCompactAfter + 8);
  knot_values_.reserve((2 * kCompactAfter + 8) * static_cast<size_t>(dims_));
}

Result<std::unique_ptr<SynthesisStream>> SynthesisStream::Create(
    std::shared_ptr<const Synthesizer> synthesizer, const SynthesisOptions& options) {
  if (!synthesizer) return InvalidArgumentError("no synthesizer");
  const Model& model = synthesizer->model();
  if (options.output_rate && !options.output_rate->valid()) {
    return InvalidArgumentError("output_rate must be a positive rational up to 1e6/1");
  }
  if (!(options.min_relative_time > 0 && options.min_relative_time <= options.max_relative_time &&
        options.max_relative_time < 1)) {
    return InvalidArgumentError("relative time range must satisfy 0 < min <= max < 1");
  }
  if (!std::isfinite(options.articulation_gain) || options.articulation_gain <= 0 ||
      options.articulation_gain > 10) {
    return InvalidArgumentError("articulation_gain must be in (0, 10]");
  }
  if (!std::isfinite(options.silence_hold_min_s) || options.silence_hold_min_s < 0 ||
      !std::isfinite(options.silence_hold_margin_s) || options.silence_hold_margin_s <= 0) {
    return InvalidArgumentError("silence hold times must be finite, min >= 0 and margin > 0");
  }
  if (options.max_tree_depth < 0) return InvalidArgumentError("max_tree_depth must be >= 0");
  for (size_t i = 0; i < options.markers.size(); ++i) {
    const int m = options.markers[i];
    if (m < 0 || m >= static_cast<int>(model.marker_names.size())) {
      return InvalidArgumentError("markers[" + std::to_string(i) + "] = " + std::to_string(m) +
                                  " is not a marker index of model '" + model.name + "' (0.." +
                                  std::to_string(model.marker_names.size() - 1) + ")");
    }
  }
  return std::unique_ptr<SynthesisStream>(new SynthesisStream(std::move(synthesizer), options));
}

Status SynthesisStream::Push(std::string_view label, Ticks start, Ticks end) {
  const auto id = synth_->model().phones.Find(label);
  if (!id) {
    return InvalidArgumentError("phone " + std::to_string(phones_pushed_) + ": unknown phone '" +
                                std::string(label) + "' (not in the phone set of model '" +
                                synth_->model().name + "')");
  }
  return Push(TimedPhone{*id, start, end});
}

Status SynthesisStream::Push(const TimedPhone& phone) {
  // Messages are built only on the error paths: Push runs once per phone of every stream.
  const auto where = [&] { return "phone " + std::to_string(phones_pushed_); };
  if (finished_) return FailedPreconditionError(where() + ": pushed after Finish");
  const Model& model = synth_->model();
  if (phone.phone < 0 || phone.phone >= model.phones.size()) {
    return InvalidArgumentError(where() + ": phone id " + std::to_string(phone.phone) +
                                " is outside the phone set (0.." +
                                std::to_string(model.phones.size() - 1) + ")");
  }
  const auto name = [&] { return where() + " ('" + model.phones.name(phone.phone) + "')"; };
  if (phone.start < 0) return InvalidArgumentError(name() + ": negative start time");
  if (phone.end > kMaxPhoneTime) {
    return InvalidArgumentError(name() + ": end " + Seconds(phone.end) + " exceeds the limit of " +
                                Seconds(kMaxPhoneTime));
  }
  if (phone.end <= phone.start) {
    return InvalidArgumentError(name() + ": end " + Seconds(phone.end) + " is not after start " +
                                Seconds(phone.start));
  }
  if (phones_pushed_ > 0 && phone.start != last_end_) {
    const char* what = phone.start < last_end_ ? "overlaps or is before" : "leaves a gap after";
    return InvalidArgumentError(name() + ": start " + Seconds(phone.start) + " " + what +
                                " the previous phone's end " + Seconds(last_end_) +
                                " (phones must be sorted and contiguous)");
  }
  if (pending_) {
    AddKnots(*pending_, previous_phone_, phone.phone);
    previous_phone_ = pending_->phone;
  }
  pending_ = phone;
  last_end_ = phone.end;
  ++phones_pushed_;
  UpdateReady();
  return Status::Ok();
}

Status SynthesisStream::Finish() {
  if (finished_) return FailedPreconditionError("Finish called twice");
  if (phones_pushed_ == 0) return InvalidArgumentError("no phones: the sequence is empty");
  AddKnots(*pending_, previous_phone_, synth_->model().phones.silence());
  pending_.reset();
  finished_ = true;
  UpdateReady();
  return Status::Ok();
}

void SynthesisStream::AddKnots(const TimedPhone& phone, PhoneId left, PhoneId right) {
  const Model& model = synth_->model();
  const Tree& tree =
      model.trees[static_cast<size_t>(model.tree_for_phone[static_cast<size_t>(phone.phone)])];
  const int node = tree.Walk(model.questions, left, right, options_.max_tree_depth);
  const auto target = tree.centroids.row(node);
  const double start = TicksToSeconds(phone.start);
  const double duration = TicksToSeconds(phone.end) - start;
  auto push_knot = [&](double t, bool flat) {
    knot_times_.push_back(t);
    knot_flat_.push_back(flat ? 1 : 0);
    for (int k = 0; k < dims_; ++k) {
      knot_values_.push_back(static_cast<float>(target(k) * options_.articulation_gain));
    }
  };
  const bool hold = options_.silence_hold_min_s > 0 && phone.phone == model.phones.silence() &&
                    duration > options_.silence_hold_min_s;
  if (hold) {
    const double margin = std::min(options_.silence_hold_margin_s, duration / 3.0);
    push_knot(start + margin, true);
    push_knot(start + duration - margin, true);
    return;
  }
  const double r =
      std::clamp(target(dims_), options_.min_relative_time, options_.max_relative_time);
  push_knot(start + r * duration, false);
}

void SynthesisStream::UpdateReady() {
  if (finished_) {
    ready_ = rate_.FramesCovering(last_end_);
    return;
  }
  const size_t n = knot_times_.size();
  if (n == 0) return;
  // Final: frames at or before the first knot (held), and frames before knot n-2.
  const double bound = n >= 3 ? knot_times_[n - 2] : knot_times_[0];
  const bool inclusive = n < 3;
  int64_t f = static_cast<int64_t>(bound * rate_.hz()) + 2;
  while (f > 0 &&
         (inclusive ? rate_.FrameSeconds(f - 1) > bound : rate_.FrameSeconds(f - 1) >= bound)) {
    --f;
  }
  ready_ = std::max(ready_, f);
}

bool SynthesisStream::Next(float* out) {
  if (next_frame_ >= ready_) return false;
  const double t = rate_.FrameSeconds(next_frame_);
  const size_t n = knot_times_.size();
  segment_hint_ = EvaluateSpline(knot_times_.data(), knot_values_.data(), knot_flat_.data(), n,
                                 static_cast<size_t>(dims_), t, options_.interpolation,
                                 coefficients_.data(), segment_hint_);
  Eigen::Map<Eigen::VectorXf> frame(out, mean_->size());
  frame.noalias() = *basis_ * coefficients_;
  frame += *mean_;
  ++next_frame_;
  // Segment i needs knot i-1; drop the knots before that once enough have piled up.
  if (segment_hint_ > kCompactAfter) {
    const size_t drop = segment_hint_ - 1;
    knot_times_.erase(knot_times_.begin(), knot_times_.begin() + static_cast<std::ptrdiff_t>(drop));
    knot_flat_.erase(knot_flat_.begin(), knot_flat_.begin() + static_cast<std::ptrdiff_t>(drop));
    knot_values_.erase(
        knot_values_.begin(),
        knot_values_.begin() + static_cast<std::ptrdiff_t>(drop * static_cast<size_t>(dims_)));
    segment_hint_ = 1;
  }
  return true;
}

Result<std::vector<float>> SynthesizeFrames(std::shared_ptr<const Synthesizer> synthesizer,
                                            const std::vector<TimedPhone>& phones,
                                            const SynthesisOptions& options) {
  LIPCART_ASSIGN_OR_RETURN(auto stream, SynthesisStream::Create(std::move(synthesizer), options));
  for (const auto& p : phones) LIPCART_RETURN_IF_ERROR(stream->Push(p));
  LIPCART_RETURN_IF_ERROR(stream->Finish());
  if (stream->total_frames() > options.max_whole_sequence_frames) {
    return ResourceExhaustedError("the phones span " + std::to_string(stream->total_frames()) +
                                  " frames, more than the whole-sequence limit of " +
                                  std::to_string(options.max_whole_sequence_frames));
  }
  const auto dims = static_cast<size_t>(stream->frame_dims());
  std::vector<float> frames(static_cast<size_t>(stream->total_frames()) * dims);
  for (size_t f = 0; stream->Next(frames.data() + f * dims); ++f) {
  }
  return frames;
}

Result<MarkerTrack> SynthesizeTrack(std::shared_ptr<const Synthesizer> synthesizer,
                                    const std::vector<TimedPhone>& phones,
                                    const SynthesisOptions& options) {
  if (!synthesizer) return InvalidArgumentError("no synthesizer");
  const Model& model = synthesizer->model();
  const FrameRate rate = options.output_rate.value_or(model.frame_rate);
  LIPCART_ASSIGN_OR_RETURN(auto frames, SynthesizeFrames(synthesizer, phones, options));
  MarkerTrack track;
  if (options.markers.empty()) {
    track.marker_names = model.marker_names;
  } else {
    for (int m : options.markers)
      track.marker_names.push_back(model.marker_names[static_cast<size_t>(m)]);
  }
  track.rate_hz = rate.hz();
  const auto dims = static_cast<Eigen::Index>(track.marker_names.size() * 3);
  const auto rows = static_cast<Eigen::Index>(frames.size()) / dims;
  track.positions =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          frames.data(), rows, dims)
          .cast<double>();
  return track;
}

}  // namespace lipcart
