// Error measures of synthesized against recorded tracks, on the same frames: RMSE over all
// markers and over the mouth, lip aperture RMSE and correlation, and errors per phone class.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/synthesizer.h"

namespace lipcart {

struct ErrorSums {
  double squared_mm2 = 0;  // sum over frames and coordinates of squared error
  int64_t values = 0;      // number of coordinates summed

  double Rmse() const { return values ? std::sqrt(squared_mm2 / static_cast<double>(values)) : 0; }
  void Add(const ErrorSums& o) {
    squared_mm2 += o.squared_mm2;
    values += o.values;
  }
};

// Synthesizes `utterance.phones` and compares every frame with the recorded track (which
// must be at the model's rate with the model's markers). Frames beyond either end are
// not compared.
Result<ErrorSums> SynthesisError(std::shared_ptr<const Synthesizer> synthesizer,
                                 const Utterance& utterance, const SynthesisOptions& options = {});

// The error of always predicting the model's mean pose.
ErrorSums MeanPoseError(const Model& model, const Utterance& utterance);

// ---- Metrics on constructed or recorded frames ----

// Broad phone classes for per-class error (from the phone features).
enum class PhoneClass : uint8_t { kSilence, kVowel, kBilabial, kLabiodental, kOtherConsonant };
inline constexpr int kNumPhoneClasses = 5;
inline constexpr int kNumPlaces = 10;  // Place values, kNone (never a consonant's) included
const char* PhoneClassName(PhoneClass c);
PhoneClass ClassOfPhone(const PhoneFeatures& f);

// Mouth markers by name: those containing "lip", "mouth", "corner" or "chin" (any case),
// plus the two lip-centre markers, which are mouth markers whatever they are called.
std::vector<int> DefaultMouthMarkers(const std::vector<std::string>& names, int upper_lip,
                                     int lower_lip);
// Indices of `wanted` in `names`; NotFound names the first missing one and `source`.
Result<std::vector<int>> FindMarkers(const std::vector<std::string>& names,
                                     const std::vector<std::string>& wanted,
                                     std::string_view source);

// Which columns of a frame the metrics read.
struct FrameLayout {
  std::vector<int> mouth_markers;
  int upper_lip = -1;  // marker indices of the lip centres
  int lower_lip = -1;
  int vertical_axis = 1;  // 0 = x, 1 = y, 2 = z
};

// Upper minus lower lip centre along the vertical axis, one value per frame (rows).
Eigen::VectorXd LipAperture(const Eigen::MatrixXd& frames, int upper_lip, int lower_lip,
                            int vertical_axis);

// Pearson correlation of two equally long series; NaN when either is constant or empty.
double PearsonCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

// The phone each frame lies in (frame time in [start, end)), or -1 outside every phone.
std::vector<int> FramePhones(const std::vector<TimedPhone>& phones, FrameRate rate, int frames);

// One utterance's headline numbers.
struct UtteranceScore {
  std::string id;
  int64_t frames = 0;
  double rmse_mm = 0, mouth_rmse_mm = 0, aperture_rmse_mm = 0;
  double aperture_correlation = 0;  // NaN when undefined (a constant track)
};

struct ClassErrors {
  int64_t frames = 0;
  ErrorSums all, mouth;
};

// Errors of predicted against real frames, summed over utterances.
class TrackMetrics {
 public:
  // `real` and `predicted` are frames x 3M with the same shape; `phones` give the classes.
  // Fails on shapes that differ or a layout outside the frame.
  Status Add(const std::string& id, const Eigen::MatrixXd& real, const Eigen::MatrixXd& predicted,
             const FrameLayout& layout, const std::vector<TimedPhone>& phones,
             const PhoneSet& phone_set, FrameRate rate);

  ErrorSums all, mouth;
  ErrorSums aperture;  // one value per frame
  std::array<ClassErrors, kNumPhoneClasses> by_class;
  std::array<ClassErrors, kNumPlaces> by_place;  // consonants only, indexed by Place
  std::vector<UtteranceScore> utterances;

  int64_t frames() const { return aperture.values; }
  // Correlation of the apertures over all frames pooled, and the mean of the per-utterance
  // correlations (which ignores offsets between utterances); NaN when undefined.
  double PooledApertureCorrelation() const;
  double MeanApertureCorrelation() const;
  // Mean and standard deviation of the recorded aperture over all frames, for scale.
  double RealApertureMean() const;
  double RealApertureSd() const;

 private:
  std::vector<double> real_aperture_, predicted_aperture_;
};

// ---- Held-out evaluation of a model ----

struct EvalOptions {
  bool test_split_only = true;             // IsTestUtterance ids only, else all
  std::vector<std::string> mouth_markers;  // empty: DefaultMouthMarkers
  SynthesisOptions synthesis;              // the method's options; baselines derive from it
  // When enabled, every predicted frame (the mean pose too) is aligned to this head frame
  // before it is compared: a model trained without --rigid, scored in another model's frame.
  HeadFrame align_predictions;
};

struct EvalVariant {
  std::string key;          // JSON key, e.g. "trees_catmull_rom"
  std::string label;        // for people
  std::string short_label;  // for table columns
  TrackMetrics metrics;
};

struct ModelEvaluation {
  int utterances = 0;
  std::vector<std::string> mouth_markers;
  std::string upper_lip, lower_lip;
  int vertical_axis = 1;
  // The method, then the baselines: trees + linear, per-phone target (trees cut to the root)
  // with Catmull-Rom and with linear, and the mean pose.
  std::vector<EvalVariant> variants;
};

// Checks that `corpus` has exactly the model's markers, naming what is missing or extra.
Status CheckCorpusMatchesModel(const Corpus& corpus, const Model& model);

// Synthesizes the utterance and returns the frames that overlap the recorded track
// (min of both lengths) x model output dims.
Result<Eigen::MatrixXd> SynthesizeForUtterance(std::shared_ptr<const Synthesizer> synthesizer,
                                               const Utterance& utterance,
                                               const SynthesisOptions& options);

// Every variant on the same frames of the split. Fails on a corpus that does not match the
// model, unknown mouth markers or an empty split.
Result<ModelEvaluation> EvaluateModel(std::shared_ptr<const Synthesizer> synthesizer,
                                      const Corpus& corpus, const EvalOptions& options);

}  // namespace lipcart
