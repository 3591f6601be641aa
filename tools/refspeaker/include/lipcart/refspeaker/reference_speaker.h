// The reference speaker: a synthetic talking face that stands in for a facial mocap corpus.
// Given timed phones it produces a 58-marker track whose motion is a context-dependent
// function of the phone sequence (articulatory targets blended by Cohen-Massaro
// coarticulation), plus the nuisances of real recordings: speaking-rate and strength
// variation, per-occurrence jitter, head motion, blinks, occasional smiles and sensor noise.
// See docs/reference-speaker.md for the model and what it leaves out.
//
// Thread safety: all functions are safe to call concurrently; outputs depend only on the
// arguments (same seed and options -> bit-identical output).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lipcart/labels.h"
#include "lipcart/marker_track.h"
#include "lipcart/refspeaker/face_geometry.h"
#include "lipcart/status.h"
#include "lipcart/timing.h"

namespace lipcart::refspeaker {

struct SpeakerOptions {
  FrameRate rate;                    // output frame rate; default 60000/1001 = 59.94 Hz
  double sensor_noise_mm = 0.1;      // mm: sd of white noise added to every coordinate
  double head_rotation_deg = 0.5;    // deg: peak rigid head rotation per axis (slow sines)
  double head_translation_mm = 0.5;  // mm: peak rigid head translation per axis
  bool blinks = true;                // eyelid blinks every 3-6 s, ~150 ms long
  double smile_probability = 0.06;   // fraction of utterances with one smile stretch
  double rate_spread = 0.08;         // relative sd of the per-utterance duration scale
  double strength_spread = 0.1;      // relative sd of per-utterance articulation strength
  double jitter = 0.08;              // relative sd of per-occurrence target jitter
  double max_seconds = 600.0;        // s: longer inputs are rejected (OutOfRange)

  // Options with sensor noise and head motion off (articulation, blinks, smiles and the
  // other variability unchanged): the face in its own head frame, for checking geometry.
  static SpeakerOptions NoiseFree();
};

// A tick interval [start, end).
struct Span {
  Ticks start = 0;
  Ticks end = 0;
};

struct Utterance {
  std::string id;
  MarkerTrack track;                 // MarkerNames(), options.rate, mm
  std::vector<LabelSegment> labels;  // the phones as spoken (after the duration scale)
  // Ground truth, not observable in real recordings.
  std::vector<Span> smiles;      // smile stretches including their ramps
  std::vector<Span> blinks;      // eyelid closures
  double duration_scale = 1.0;   // the input durations were multiplied by this
  double strength = 1.0;         // articulation strength (1 = nominal)
  Eigen::MatrixXd articulation;  // frames x kNumParams, the blended articulatory parameters
};

// MarkerNames() (face_geometry.h): exactly 58 unique names, including "UpperLipCenter" and
// "LowerLipCenter" (outer vermilion midline) and "UpperLipInnerCenter"/"LowerLipInnerCenter".

// Speaks `phones` (contiguous, ARPAbet names of DefaultEnglishPhoneSet(); silence "sil").
// The track covers frames 0 .. rate.FramesCovering(end of the last label) - 1 of the
// returned (possibly rescaled) labels; time before the first label is silence.
// Errors: InvalidArgument for an empty list, an unknown phone (named, with its index),
// non-contiguous or empty segments, or bad options; OutOfRange beyond max_seconds.
Result<Utterance> Speak(std::string id, const std::vector<LabelSegment>& phones, uint64_t seed,
                        const SpeakerOptions& options = {});

struct RandomTextOptions {
  double pause_probability = 0.1;  // chance of a short pause between two words
  // Chance that an eligible phone takes its TIMIT-style variant (ax ix axr ux dx nx hv el en
  // em), so that every phone of the default set is reachable; 0 gives the CMU 39 only.
  double variant_probability = 0.03;
};

// English-like words (CV, CVC, CCV, CVCC... syllables) with silence at both ends and
// occasional pauses; durations like read speech. Contiguous from 0, 1 ms resolution.
std::vector<LabelSegment> RandomPhoneSequence(int num_words, uint64_t seed);
std::vector<LabelSegment> RandomPhoneSequence(int num_words, uint64_t seed,
                                              const RandomTextOptions& options);

// Writes dir/<id>.trc, dir/<id>.lab (HTK) and dir/<id>.expr (the smile spans, ground truth
// for expression screening; FormatExpressionSpans), creating dir if needed.
Status WriteUtterance(const Utterance& u, const std::filesystem::path& dir);

}  // namespace lipcart::refspeaker
