#include "lipcart/refspeaker/articulation.h"

#include <string>
#include <vector>

namespace lipcart::refspeaker {
namespace {

// Rest pose: jaw nearly closed, lips lightly together (closure 0.5 plus the clamp).
constexpr ParamInfo kParamInfo[kNumParams] = {
    {"jaw_open", "deg", 1.0, -0.5, 14.0, 5.0, true},
    {"lip_round", "1", 0.05, 0.0, 1.2, 1.0, true},
    {"lip_protrude", "1", 0.0, 0.0, 1.2, 1.0, true},
    {"lip_spread", "1", 0.05, 0.0, 1.2, 1.0, true},
    {"upper_lip_raise", "mm", 0.0, -2.0, 6.0, 2.0, true},
    {"lower_lip_raise", "mm", 0.0, -5.0, 6.0, 2.0, true},
    // No jitter on closure: a bilabial that fails to close is not a variant of a bilabial.
    {"lip_closure", "1", 0.5, 0.0, 1.0, 0.0, false},
    {"labiodental_tuck", "1", 0.0, 0.0, 1.0, 0.1, false},
};

void SetLips(PhoneArticulation& a, double dominance, double rate_ant, double rate_car) {
  for (int p : {kRound, kProtrude, kSpread}) {
    a.dominance[p] = dominance;
    a.rate_anticipatory[p] = rate_ant;
    a.rate_carryover[p] = rate_car;
  }
}

// Defaults shared by every phone; the feature rules below override them.
PhoneArticulation Base() {
  PhoneArticulation a;
  a.target[0] = RestPose();
  a.center_fraction = {0.5, 0.5};
  const ParamVector dominance = {0.5, 0.08, 0.08, 0.08, 0.2, 0.2, 0.1, 0.1};
  const ParamVector rate = {32, 20, 20, 20, 35, 35, 90, 90};
  a.dominance = dominance;
  a.rate_anticipatory = rate;
  a.rate_carryover = rate;
  return a;
}

struct VowelShape {
  const char* name;
  double jaw, round, spread;  // deg, 0..1, 0..1
};

// Jaw follows height, spread follows frontness, rounding the feature; hand-tuned per vowel.
constexpr VowelShape kVowels[] = {
    {"iy", 1.8, 0.0, 0.9},  {"ih", 2.5, 0.0, 0.6},    {"ey", 4.0, 0.0, 0.5},
    {"eh", 4.2, 0.0, 0.5},  {"ae", 6.3, 0.0, 0.55},   {"aa", 7.4, 0.0, 0.05},
    {"ah", 4.5, 0.0, 0.1},  {"ao", 5.5, 0.5, 0.0},    {"ow", 4.5, 0.6, 0.0},
    {"uh", 2.5, 0.6, 0.0},  {"uw", 1.8, 1.0, 0.0},    {"er", 3.0, 0.35, 0.05},
    {"ay", 6.2, 0.0, 0.1},  {"aw", 6.2, 0.05, 0.05},  {"oy", 5.0, 0.6, 0.0},
    {"ax", 3.0, 0.0, 0.1},  {"axr", 3.0, 0.35, 0.05}, {"ix", 2.5, 0.0, 0.3},
    {"ux", 2.0, 0.8, 0.05},
};

// Offglide targets of the diphthongs (the second target, late in the phone).
constexpr VowelShape kOffglides[] = {
    {"ay", 2.5, 0.0, 0.55}, {"aw", 2.5, 0.7, 0.0},  {"ey", 2.2, 0.0, 0.8},
    {"ow", 2.2, 0.9, 0.0},  {"oy", 2.3, 0.05, 0.6},
};

ParamVector VowelTarget(const VowelShape& v, const PhoneFeatures& f) {
  ParamVector t = RestPose();
  t[kJaw] = v.jaw;
  t[kRound] = v.round;
  t[kProtrude] = 0.8 * v.round + (f.rhotic ? 0.1 : 0.0);
  t[kSpread] = v.spread;
  // Open vowels lift the upper lip and drop the lower lip beyond the jaw; spreading
  // retracts the lips and shows the teeth.
  t[kUpperRaise] = 0.4 + 0.16 * v.jaw + 0.6 * v.spread;
  t[kLowerRaise] = 0.8 - 0.4 * v.jaw + 0.5 * v.round;
  t[kClosure] = 0.0;
  t[kTuck] = 0.0;
  return t;
}

PhoneArticulation VowelArticulation(const Phone& phone) {
  const PhoneFeatures& f = phone.features;
  PhoneArticulation a = Base();
  VowelShape shape{"", 4.0, 0.0, 0.1};
  for (const auto& v : kVowels) {
    if (phone.name == v.name) shape = v;
  }
  a.target[0] = VowelTarget(shape, f);
  a.dominance[kJaw] = 1.0;
  a.dominance[kUpperRaise] = a.dominance[kLowerRaise] = 0.8;
  a.dominance[kClosure] = 0.1;
  a.dominance[kTuck] = 0.05;
  if (f.rounded || f.rhotic) {
    // Rounding spreads far ahead (anticipation) and less far behind (carry-over).
    SetLips(a, 1.2, 9.0, 22.0);
  } else if (f.backness == VowelBackness::kFront) {
    SetLips(a, 0.7, 18.0, 22.0);
  } else {
    SetLips(a, 0.4, 20.0, 20.0);
  }
  for (const auto& g : kOffglides) {
    if (phone.name == g.name) {
      a.num_targets = 2;
      a.target[1] = VowelTarget(g, f);
      a.center_fraction = {0.3, 0.8};
      a.plateau_fraction = 0.15;
    }
  }
  // Schwa-like vowels are weak: they take jaw and lips from their neighbours.
  if (phone.name == "ax" || phone.name == "ix" || phone.name == "axr") {
    for (double& d : a.dominance) d *= 0.2;
  } else if (phone.name == "ah") {
    for (double& d : a.dominance) d *= 0.6;
  }
  return a;
}

PhoneArticulation ConsonantArticulation(const Phone& phone) {
  const PhoneFeatures& f = phone.features;
  const std::string& n = phone.name;
  PhoneArticulation a = Base();
  ParamVector& t = a.target[0];
  ParamVector& d = a.dominance;
  auto Set = [&](int p, double target, double dominance) {
    t[p] = target;
    d[p] = dominance;
  };
  a.plateau_fraction = 0.35;
  t[kJaw] = 2.0;
  t[kUpperRaise] = 0.5;
  t[kClosure] = 0.0;
  if (f.manner == Manner::kStop) a.center_fraction = {0.45, 0.45};  // closure before burst
  switch (f.place) {
    case Place::kBilabial:
      // Full closure dominates everything around it; the lips are free to round.
      Set(kJaw, 1.2, 0.6);
      Set(kClosure, 1.0, 4.0);
      a.rate_anticipatory[kClosure] = a.rate_carryover[kClosure] = 100.0;
      Set(kLowerRaise, 1.0, 0.5);
      t[kProtrude] = 0.15;
      SetLips(a, 0.12, 20.0, 20.0);
      break;
    case Place::kLabiodental:
      Set(kTuck, 1.0, 4.0);
      Set(kUpperRaise, 1.8, 1.0);
      Set(kJaw, 1.3, 0.8);
      d[kClosure] = 1.0;
      t[kRound] = 0.0;
      t[kSpread] = 0.2;
      SetLips(a, 0.3, 25.0, 25.0);
      break;
    case Place::kDental:
      Set(kJaw, 2.2, 0.7);
      Set(kLowerRaise, -0.5, 0.4);
      Set(kUpperRaise, 1.0, 0.4);
      break;
    case Place::kAlveolar:
      Set(kJaw, 1.8, 0.6);
      if (f.manner == Manner::kFricative) {  // sibilants need the teeth close together
        Set(kJaw, 0.8, 1.5);
        Set(kSpread, 0.35, 0.25);
        Set(kUpperRaise, 1.0, 0.3);
      } else if (f.manner == Manner::kLateral) {
        Set(kJaw, 2.8, 0.4);
      } else if (f.manner == Manner::kFlap) {
        d[kJaw] = 0.2;
      }
      SetLips(a, f.manner == Manner::kFricative ? 0.12 : 0.06, 20.0, 20.0);
      if (f.manner == Manner::kFricative) d[kSpread] = 0.25;
      break;
    case Place::kPostalveolar:
      t[kRound] = 0.55;
      t[kProtrude] = 0.9;
      t[kSpread] = 0.0;
      SetLips(a, 0.9, 15.0, 20.0);
      d[kProtrude] = 1.0;
      Set(kJaw, n == "r" ? 2.0 : 1.0, n == "r" ? 0.4 : 1.2);
      Set(kUpperRaise, 1.5, 0.5);
      if (n == "r") {
        t[kProtrude] = 0.55;
        SetLips(a, 0.7, 15.0, 20.0);
        Set(kClosure, 0.15, 0.3);
      }
      break;
    case Place::kPalatal:
      Set(kJaw, 1.5, 0.5);
      t[kSpread] = 0.6;
      SetLips(a, 0.5, 20.0, 20.0);
      break;
    case Place::kVelar:
      Set(kJaw, 2.5, 0.35);
      SetLips(a, 0.05, 20.0, 20.0);
      break;
    case Place::kGlottal:
      // /h/ has no oral gesture: everything comes from the neighbours.
      t[kJaw] = 3.0;
      for (double& x : d) x = 0.03;
      break;
    case Place::kLabiovelar:
      t[kRound] = 1.0;
      t[kProtrude] = 1.0;
      t[kSpread] = 0.0;
      SetLips(a, 3.0, 9.0, 18.0);
      Set(kClosure, 0.3, 1.0);
      Set(kJaw, 1.5, 0.6);
      t[kLowerRaise] = 1.0;
      break;
    case Place::kNone:
      break;
  }
  return a;
}

PhoneArticulation SilenceArticulation() {
  PhoneArticulation a = Base();
  a.plateau_fraction = 0.5;
  for (int p = 0; p < kNumParams; ++p) {
    a.dominance[p] = 0.25;
    a.rate_anticipatory[p] = a.rate_carryover[p] = 15.0;
  }
  return a;
}

std::vector<PhoneArticulation> BuildTable() {
  const PhoneSet& set = DefaultEnglishPhoneSet();
  std::vector<PhoneArticulation> table;
  table.reserve(static_cast<size_t>(set.size()));
  for (const Phone& phone : set.phones()) {
    switch (phone.features.kind) {
      case PhoneKind::kSilence:
        table.push_back(SilenceArticulation());
        break;
      case PhoneKind::kVowel:
        table.push_back(VowelArticulation(phone));
        break;
      case PhoneKind::kConsonant:
        table.push_back(ConsonantArticulation(phone));
        break;
    }
    if (table.back().num_targets == 1) table.back().target[1] = table.back().target[0];
  }
  return table;
}

}  // namespace

const ParamInfo& GetParamInfo(int param) { return kParamInfo[param]; }

ParamVector RestPose() {
  ParamVector v{};
  for (int p = 0; p < kNumParams; ++p) v[p] = kParamInfo[p].rest;
  return v;
}

const PhoneArticulation& ArticulationOf(PhoneId id) {
  static const auto* const kTable = new std::vector<PhoneArticulation>(BuildTable());
  return (*kTable)[static_cast<size_t>(id)];
}

}  // namespace lipcart::refspeaker
