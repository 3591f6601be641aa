#include "lipcart/phone_set.h"

#include <cctype>
#include <unordered_set>

namespace lipcart {
namespace {

using H = VowelHeight;
using B = VowelBackness;
using P = Place;
using M = Manner;

Phone Vowel(const char* name, H h, B b, bool rounded, bool diphthong = false, bool rhotic = false) {
  PhoneFeatures f;
  f.kind = PhoneKind::kVowel;
  f.height = h;
  f.backness = b;
  f.rounded = rounded;
  f.diphthong = diphthong;
  f.rhotic = rhotic;
  f.voiced = true;
  return {name, f};
}

Phone Consonant(const char* name, P place, M manner, bool voiced, bool rounded = false,
                bool syllabic = false, bool rhotic = false) {
  PhoneFeatures f;
  f.kind = PhoneKind::kConsonant;
  f.place = place;
  f.manner = manner;
  f.voiced = voiced;
  f.rounded = rounded;
  f.syllabic = syllabic;
  f.rhotic = rhotic;
  return {name, f};
}

std::vector<Phone> EnglishPhones() {
  PhoneFeatures silence;
  silence.kind = PhoneKind::kSilence;
  return {
      {"sil", silence},
      // CMU vowels
      Vowel("aa", H::kLow, B::kBack, false),
      Vowel("ae", H::kLow, B::kFront, false),
      Vowel("ah", H::kMid, B::kCentral, false),
      Vowel("ao", H::kMid, B::kBack, true),
      Vowel("aw", H::kLow, B::kCentral, true, true),
      Vowel("ay", H::kLow, B::kCentral, false, true),
      Vowel("eh", H::kMid, B::kFront, false),
      Vowel("er", H::kMid, B::kCentral, false, false, true),
      Vowel("ey", H::kMid, B::kFront, false, true),
      Vowel("ih", H::kHigh, B::kFront, false),
      Vowel("iy", H::kHigh, B::kFront, false),
      Vowel("ow", H::kMid, B::kBack, true, true),
      Vowel("oy", H::kMid, B::kBack, true, true),
      Vowel("uh", H::kHigh, B::kBack, true),
      Vowel("uw", H::kHigh, B::kBack, true),
      // TIMIT / Festival radio vowel extensions
      Vowel("ax", H::kMid, B::kCentral, false),
      Vowel("axr", H::kMid, B::kCentral, false, false, true),
      Vowel("ix", H::kHigh, B::kCentral, false),
      Vowel("ux", H::kHigh, B::kCentral, true),
      // CMU consonants
      Consonant("b", P::kBilabial, M::kStop, true),
      Consonant("p", P::kBilabial, M::kStop, false),
      Consonant("m", P::kBilabial, M::kNasal, true),
      Consonant("f", P::kLabiodental, M::kFricative, false),
      Consonant("v", P::kLabiodental, M::kFricative, true),
      Consonant("th", P::kDental, M::kFricative, false),
      Consonant("dh", P::kDental, M::kFricative, true),
      Consonant("t", P::kAlveolar, M::kStop, false),
      Consonant("d", P::kAlveolar, M::kStop, true),
      Consonant("n", P::kAlveolar, M::kNasal, true),
      Consonant("s", P::kAlveolar, M::kFricative, false),
      Consonant("z", P::kAlveolar, M::kFricative, true),
      Consonant("l", P::kAlveolar, M::kLateral, true),
      Consonant("r", P::kPostalveolar, M::kApproximant, true, true, false, true),
      Consonant("sh", P::kPostalveolar, M::kFricative, false, true),
      Consonant("zh", P::kPostalveolar, M::kFricative, true, true),
      Consonant("ch", P::kPostalveolar, M::kAffricate, false, true),
      Consonant("jh", P::kPostalveolar, M::kAffricate, true, true),
      Consonant("y", P::kPalatal, M::kApproximant, true),
      Consonant("k", P::kVelar, M::kStop, false),
      Consonant("g", P::kVelar, M::kStop, true),
      Consonant("ng", P::kVelar, M::kNasal, true),
      Consonant("w", P::kLabiovelar, M::kApproximant, true, true),
      Consonant("hh", P::kGlottal, M::kFricative, false),
      // TIMIT / Festival radio consonant extensions
      Consonant("hv", P::kGlottal, M::kFricative, true),
      Consonant("dx", P::kAlveolar, M::kFlap, true),
      Consonant("nx", P::kAlveolar, M::kNasal, true),
      Consonant("el", P::kAlveolar, M::kLateral, true, false, true),
      Consonant("em", P::kBilabial, M::kNasal, true, false, true),
      Consonant("en", P::kAlveolar, M::kNasal, true, false, true),
  };
}

}  // namespace

const char* PlaceName(Place p) {
  switch (p) {
    case Place::kNone:
      return "None";
    case Place::kBilabial:
      return "Bilabial";
    case Place::kLabiodental:
      return "Labiodental";
    case Place::kDental:
      return "Dental";
    case Place::kAlveolar:
      return "Alveolar";
    case Place::kPostalveolar:
      return "Postalveolar";
    case Place::kPalatal:
      return "Palatal";
    case Place::kVelar:
      return "Velar";
    case Place::kGlottal:
      return "Glottal";
    case Place::kLabiovelar:
      return "Labiovelar";
  }
  return "?";
}

const char* MannerName(Manner m) {
  switch (m) {
    case Manner::kNone:
      return "None";
    case Manner::kStop:
      return "Stop";
    case Manner::kFricative:
      return "Fricative";
    case Manner::kAffricate:
      return "Affricate";
    case Manner::kNasal:
      return "Nasal";
    case Manner::kApproximant:
      return "Approximant";
    case Manner::kLateral:
      return "Lateral";
    case Manner::kFlap:
      return "Flap";
  }
  return "?";
}

const char* HeightName(VowelHeight h) {
  switch (h) {
    case VowelHeight::kNone:
      return "None";
    case VowelHeight::kHigh:
      return "High";
    case VowelHeight::kMid:
      return "Mid";
    case VowelHeight::kLow:
      return "Low";
  }
  return "?";
}

const char* BacknessName(VowelBackness b) {
  switch (b) {
    case VowelBackness::kNone:
      return "None";
    case VowelBackness::kFront:
      return "Front";
    case VowelBackness::kCentral:
      return "Central";
    case VowelBackness::kBack:
      return "Back";
  }
  return "?";
}

std::string PhoneSet::Validate(const std::vector<Phone>& phones) {
  if (phones.empty()) return "phone set is empty";
  std::unordered_set<std::string> seen;
  int silences = 0;
  for (size_t i = 0; i < phones.size(); ++i) {
    const auto& p = phones[i];
    if (p.name.empty()) return "phone " + std::to_string(i) + " has an empty name";
    if (NormalizePhoneLabel(p.name) != p.name && p.features.kind != PhoneKind::kSilence) {
      return "phone name '" + p.name + "' is not normalised (lower case, no stress digit)";
    }
    if (!seen.insert(p.name).second) return "phone '" + p.name + "' appears twice";
    if (p.features.kind == PhoneKind::kSilence) ++silences;
  }
  if (silences != 1) {
    return "phone set needs exactly one silence phone, has " + std::to_string(silences);
  }
  return "";
}

PhoneSet::PhoneSet(std::vector<Phone> phones) : phones_(std::move(phones)) {
  for (size_t i = 0; i < phones_.size(); ++i) {
    if (phones_[i].features.kind == PhoneKind::kSilence) silence_ = static_cast<PhoneId>(i);
  }
}

std::optional<PhoneId> PhoneSet::Find(std::string_view raw_label) const {
  const std::string name = NormalizePhoneLabel(raw_label);
  if (name == "sil") return silence_;
  for (size_t i = 0; i < phones_.size(); ++i) {
    if (phones_[i].name == name) return static_cast<PhoneId>(i);
  }
  return std::nullopt;
}

std::string NormalizePhoneLabel(std::string_view label) {
  std::string s;
  s.reserve(label.size());
  for (char c : label) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  // ARPAbet stress digits come last: AH0, IY1, EY2.
  while (s.size() > 1 && (s.back() == '0' || s.back() == '1' || s.back() == '2')) s.pop_back();
  if (s.empty() || s == "sil" || s == "pau" || s == "sp" || s == "h#" || s == "#") return "sil";
  return s;
}

const PhoneSet& DefaultEnglishPhoneSet() {
  static const PhoneSet kSet(EnglishPhones());
  return kSet;
}

}  // namespace lipcart
