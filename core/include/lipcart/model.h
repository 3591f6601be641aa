// A trained lipcart model: everything synthesis needs, read-only once built. Share one
// loaded model between threads as std::shared_ptr<const Model>; it is never mutated.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lipcart/events.h"
#include "lipcart/head_frame.h"
#include "lipcart/klt.h"
#include "lipcart/phone_set.h"
#include "lipcart/questions.h"
#include "lipcart/timing.h"
#include "lipcart/tree.h"

namespace lipcart {

// How the model was trained; stored in the model file for provenance.
struct TrainingOptions {
  int dims = 20;                        // KLT dimension K
  double klt_fraction = 0.25;           // share of utterances the KLT is fitted on
  double time_scale = 10.0;             // weight of relative time against KLT coordinates (mm)
  double min_event_excursion_mm = 0.5;  // hysteresis of the lip-extremum detector
  EventRule event_rule = EventRule::kMostProminent;
  TreeOptions tree;
  std::string upper_lip = "UpperLipCenter";
  std::string lower_lip = "LowerLipCenter";
  int vertical_axis = 1;  // 0 = x, 1 = y, 2 = z
  FrameRate frame_rate;   // model rate, 59.94 Hz
};

// What training saw, for reports and GetModelInfo.
struct TrainingSummary {
  int64_t utterances = 0;
  int64_t frames = 0;
  int64_t phones = 0;             // phone occurrences = targets
  int64_t phones_with_event = 0;  // the rest used the phone centre
  int64_t klt_utterances = 0;
  int64_t klt_frames = 0;
  uint64_t corpus_hash = 0;  // FNV-1a of the resampled tracks and labels
  double seconds = 0;        // wall time of training
};

struct Model {
  std::string name = "unnamed";
  std::string version = "1";
  FrameRate frame_rate;
  std::vector<std::string> marker_names;  // M markers; output frames have 3 M floats
  PhoneSet phones;
  QuestionSet questions;
  Klt klt;                              // input_dims() == 3 M
  std::vector<Tree> trees;              // one per trained phone plus back-off trees
  std::vector<int32_t> tree_for_phone;  // PhoneId -> index into trees, for every phone
  TrainingOptions training;
  TrainingSummary summary;
  // Set when trained with --rigid: the corpus was aligned to this head frame, so the KLT,
  // the targets and synthesized frames are all in it.
  HeadFrame head_frame;

  int output_dims() const { return static_cast<int>(marker_names.size()) * 3; }
  int dims() const { return klt.dims(); }

  // Checks every invariant the synthesizer relies on: sizes agree, indices in range, trees
  // well formed (children after parents, no cycles), all numbers finite. The model loader
  // calls this; so should anyone who builds a Model by hand.
  Status Validate() const;
};

// The target of `phone` between `left` and `right`: K coefficients then relative time.
// Stops at `max_depth` (0 = the context-free per-phone mean).
Eigen::VectorXd LookupTarget(const Model& model, PhoneId left, PhoneId phone, PhoneId right,
                             int max_depth = 1 << 30);

}  // namespace lipcart
