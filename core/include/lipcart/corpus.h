// A training corpus: a directory of utterances, each `<id>.trc` plus `<id>.lab` (HTK) or
// `<id>.TextGrid`, loaded, validated and resampled to the model frame rate.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/gap_fill.h"
#include "lipcart/head_frame.h"
#include "lipcart/labels.h"
#include "lipcart/marker_track.h"
#include "lipcart/phone_set.h"
#include "lipcart/status.h"
#include "lipcart/synthesizer.h"
#include "lipcart/timing.h"

namespace lipcart {

struct CorpusOptions {
  FrameRate frame_rate;                      // tracks are resampled to this (59.94 Hz)
  std::string upper_lip = "UpperLipCenter";  // marker names of the lip centres
  std::string lower_lip = "LowerLipCenter";
  int vertical_axis = 1;  // 0 = x, 1 = y, 2 = z
  // Labels may end this far, or one sample period if longer, beyond the last track sample
  // before it is an error (s).
  double label_tolerance_s = 0.010;
  GapFillOptions gaps;  // missing samples: short runs filled, long runs excluded
};

// A stretch of an utterance that training leaves out, and why.
struct ExcludedSpan {
  Ticks start = 0, end = 0;
  std::string reason;  // e.g. "marker CheekL missing for 30 samples"
};

struct Utterance {
  std::string id;
  MarkerTrack track;                 // at the corpus frame rate, markers in corpus order
  std::vector<TimedPhone> phones;    // contiguous
  std::vector<MarkerGap> gaps = {};  // missing samples found at load (times in s), all filled
  // Spans training leaves out: long gaps (set at load), expressions (expression_screen.h).
  std::vector<ExcludedSpan> excluded = {};
};

struct Corpus {
  FrameRate frame_rate;
  std::vector<std::string> marker_names;
  int upper_lip = -1;  // marker indices
  int lower_lip = -1;
  int vertical_axis = 1;
  std::vector<Utterance> utterances;  // sorted by id

  int64_t num_frames() const;
  int64_t num_phones() const;
  // FNV-1a over marker names, frames and phones: identifies the data a model came from.
  uint64_t Hash() const;
};

// The fixed train/test split: an utterance is in the test set when the number formed by
// the last run of digits in its id is divisible by 5 (ids without digits are training).
bool IsTestUtterance(const std::string& id);

// Loads one utterance. Errors name the file and line: unknown phones, labels that are
// unsorted, overlapping, non-contiguous or beyond the track, and any TRC problem. Missing
// samples are filled (FillGaps, before resampling); a gap longer than `options.gaps` becomes
// an excluded span, widened by one source sample on each side (the resampler's reach).
Result<Utterance> LoadUtterance(const std::filesystem::path& trc_path,
                                const std::filesystem::path& label_path, const PhoneSet& phones,
                                const CorpusOptions& options);

// Loads every utterance of `dir` (sorted by id) without requiring a common marker set;
// with `test_only`, only the test split (IsTestUtterance). Fails on an empty directory, a
// track without labels or labels without a track, and a split with no utterances.
Result<std::vector<Utterance>> LoadUtterances(const std::filesystem::path& dir,
                                              const PhoneSet& phones, const CorpusOptions& options,
                                              bool test_only = false);

// Loads every utterance of `dir` as a corpus. Fails on an empty directory, a track without labels
// or labels without a track, markers that differ between utterances (missing ones are named), and
// lip markers that do not exist.
Result<Corpus> LoadCorpus(const std::filesystem::path& dir, const PhoneSet& phones,
                          const CorpusOptions& options);

// Builds a corpus from utterances already in memory (same checks on markers).
Result<Corpus> MakeCorpus(std::vector<Utterance> utterances, const CorpusOptions& options);

// What head stabilisation did to a corpus.
struct StabilisationReport {
  std::vector<HeadMotion> motion;   // per utterance, corpus order
  std::vector<double> spread_mm;    // per rigid marker: RigidMarkerSpread over the corpus
  std::vector<NotRigid> not_rigid;  // FindNotRigidMarkers, when some spread > the tolerance
};

// Fits a head frame to every utterance of `corpus` and aligns them all to it. Fails on
// fewer than 3 rigid markers, a repeated one, or one that is not a corpus marker (named).
// Markers that stray more than `rigid_tolerance_mm` are reported, not dropped.
Result<StabilisationReport> StabiliseCorpus(const std::vector<std::string>& rigid_markers,
                                            Corpus* corpus, HeadFrame* frame,
                                            double rigid_tolerance_mm = 0.5);
// Aligns every utterance to an existing head frame (evaluation against a --rigid model).
Status StabiliseCorpus(const HeadFrame& frame, Corpus* corpus);

// Converts label segments to phones of `phones`; errors name `source` and the line.
Result<std::vector<TimedPhone>> LabelsToPhones(const std::vector<LabelSegment>& labels,
                                               const PhoneSet& phones, std::string_view source);

}  // namespace lipcart
