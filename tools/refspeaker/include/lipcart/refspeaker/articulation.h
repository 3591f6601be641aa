// The reference speaker's articulatory parameters and the per-phone gestures that drive them.
// A phone contributes one gesture (two for diphthongs): a target in parameter space and, per
// parameter, a Cohen-Massaro dominance (magnitude plus anticipatory and carry-over decay
// rates). Parameters with weak dominance take their value from the neighbours, which is the
// context dependence the trainer has to learn.
#pragma once

#include <array>

#include "lipcart/phone_set.h"

namespace lipcart::refspeaker {

enum Param : int {
  kJaw = 0,     // jaw rotation about the hinge, degrees (opening > 0)
  kRound,       // lip rounding, 0..1 (corners move inwards)
  kProtrude,    // lip protrusion, 0..1 (lips move forwards)
  kSpread,      // lip spreading, 0..1 (corners move outwards and back)
  kUpperRaise,  // upper-lip raise, mm
  kLowerRaise,  // lower-lip raise relative to the jaw, mm
  kClosure,     // commanded lip closure, 0..1 (1 = the lips meet and press)
  kTuck,        // labiodental tuck, 0..1 (lower lip up and back under the upper teeth)
  kNumParams
};

using ParamVector = std::array<double, kNumParams>;

struct ParamInfo {
  const char* name;
  const char* unit;
  double rest;  // relaxed closed-mouth rest pose
  double min;   // physical range the blended value is clamped to
  double max;
  double jitter_scale;        // per-occurrence jitter sd = SpeakerOptions::jitter * this
  bool scales_with_strength;  // articulation strength scales (target - rest)
};

const ParamInfo& GetParamInfo(int param);
ParamVector RestPose();

// How one phone articulates; independent of its timing.
struct PhoneArticulation {
  int num_targets = 1;                      // 2 for diphthongs (onset and offglide)
  std::array<ParamVector, 2> target{};      // parameter values aimed at
  std::array<double, 2> center_fraction{};  // where in the phone each target is, 0..1
  double plateau_fraction = 0.3;            // fraction of the phone (per target) at full dominance
  ParamVector dominance{};          // magnitude, unitless; only ratios between phones matter
  ParamVector rate_anticipatory{};  // 1/s: decay of dominance before the target
  ParamVector rate_carryover{};     // 1/s: decay after the target
};

// Table for the default English phone set, indexed by PhoneId.
const PhoneArticulation& ArticulationOf(PhoneId id);

}  // namespace lipcart::refspeaker
