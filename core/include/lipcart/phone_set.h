// Phones and their phonetic features. The default set is English ARPAbet: the CMU 39, the
// TIMIT/Festival-radio extensions (ax axr ix ux dx el em en nx hv) and silence `sil`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lipcart {

using PhoneId = int32_t;

enum class PhoneKind : uint8_t { kSilence = 0, kVowel = 1, kConsonant = 2 };

// Vowel features (kNone for consonants and silence).
enum class VowelHeight : uint8_t { kNone = 0, kHigh, kMid, kLow };
enum class VowelBackness : uint8_t { kNone = 0, kFront, kCentral, kBack };

// Consonant features (kNone for vowels and silence).
enum class Place : uint8_t {
  kNone = 0,
  kBilabial,
  kLabiodental,
  kDental,
  kAlveolar,
  kPostalveolar,
  kPalatal,
  kVelar,
  kGlottal,
  kLabiovelar
};
enum class Manner : uint8_t {
  kNone = 0,
  kStop,
  kFricative,
  kAffricate,
  kNasal,
  kApproximant,
  kLateral,
  kFlap
};

// The last enumerator of each feature, for range checks of stored models. Keep these next
// to the enums: adding an enumerator means moving its kMax.
inline constexpr PhoneKind kMaxPhoneKind = PhoneKind::kConsonant;
inline constexpr VowelHeight kMaxVowelHeight = VowelHeight::kLow;
inline constexpr VowelBackness kMaxVowelBackness = VowelBackness::kBack;
inline constexpr Place kMaxPlace = Place::kLabiovelar;
inline constexpr Manner kMaxManner = Manner::kFlap;

struct PhoneFeatures {
  PhoneKind kind = PhoneKind::kConsonant;
  VowelHeight height = VowelHeight::kNone;
  VowelBackness backness = VowelBackness::kNone;
  bool rounded = false;    // lip rounding (vowels and w)
  bool diphthong = false;  // vowels whose quality moves (ay aw ey ow oy)
  bool rhotic = false;     // er axr r
  Place place = Place::kNone;
  Manner manner = Manner::kNone;
  bool voiced = false;
  bool syllabic = false;  // el em en
};

struct Phone {
  std::string name;  // normalised: lower case, no stress digit
  PhoneFeatures features;
};

const char* PlaceName(Place p);
const char* MannerName(Manner m);
const char* HeightName(VowelHeight h);
const char* BacknessName(VowelBackness b);

class PhoneSet {
 public:
  PhoneSet() = default;
  // Phone 0..n-1 in the given order. Names must be unique, non-empty and already normalised;
  // exactly one phone must be of kind kSilence. Returns an error message or "" on success.
  static std::string Validate(const std::vector<Phone>& phones);
  explicit PhoneSet(std::vector<Phone> phones);  // precondition: Validate(phones) == ""

  int size() const { return static_cast<int>(phones_.size()); }
  const Phone& phone(PhoneId id) const { return phones_[static_cast<size_t>(id)]; }
  const std::string& name(PhoneId id) const { return phone(id).name; }
  const std::vector<Phone>& phones() const { return phones_; }
  PhoneId silence() const { return silence_; }

  // Looks up a raw label after NormalizePhoneLabel. nullopt when unknown.
  std::optional<PhoneId> Find(std::string_view raw_label) const;

 private:
  std::vector<Phone> phones_;
  PhoneId silence_ = -1;
};

// Lower case, ARPAbet stress digits (0, 1, 2) stripped from the end, and the silence aliases
// `sil`, `pau`, `sp`, `h#`, `#`, and the empty label mapped to `sil`.
std::string NormalizePhoneLabel(std::string_view label);

// The default English phone set described above.
const PhoneSet& DefaultEnglishPhoneSet();

}  // namespace lipcart
