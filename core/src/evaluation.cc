#include "lipcart/evaluation.h"

#include <algorithm>
#include <cctype>
#include <limits>

namespace lipcart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

ErrorSums SquaredError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return {(a - b).squaredNorm(), a.size()};
}

// Columns of the given markers, all three axes.
Eigen::MatrixXd MarkerColumns(const Eigen::MatrixXd& frames, const std::vector<int>& markers) {
  Eigen::MatrixXd out(frames.rows(), static_cast<Eigen::Index>(3 * markers.size()));
  for (size_t i = 0; i < markers.size(); ++i) {
    out.middleCols(static_cast<Eigen::Index>(3 * i), 3) = frames.middleCols(3 * markers[i], 3);
  }
  return out;
}

}  // namespace

Result<ErrorSums> SynthesisError(std::shared_ptr<const Synthesizer> synthesizer,
                                 const Utterance& utterance, const SynthesisOptions& options) {
  const Model& model = synthesizer->model();
  if (utterance.track.marker_names != model.marker_names) {
    return InvalidArgumentError(utterance.id + ": markers differ from the model's");
  }
  LIPCART_ASSIGN_OR_RETURN(auto frames, SynthesizeForUtterance(synthesizer, utterance, options));
  return SquaredError(frames, utterance.track.positions.topRows(frames.rows()));
}

ErrorSums MeanPoseError(const Model& model, const Utterance& utterance) {
  ErrorSums e;
  const Eigen::MatrixXd diff = utterance.track.positions.rowwise() - model.klt.mean.transpose();
  e.squared_mm2 = diff.squaredNorm();
  e.values = diff.size();
  return e;
}

const char* PhoneClassName(PhoneClass c) {
  switch (c) {
    case PhoneClass::kSilence:
      return "silence";
    case PhoneClass::kVowel:
      return "vowel";
    case PhoneClass::kBilabial:
      return "bilabial";
    case PhoneClass::kLabiodental:
      return "labiodental";
    case PhoneClass::kOtherConsonant:
      return "other consonant";
  }
  return "?";
}

PhoneClass ClassOfPhone(const PhoneFeatures& f) {
  if (f.kind == PhoneKind::kSilence) return PhoneClass::kSilence;
  if (f.kind == PhoneKind::kVowel) return PhoneClass::kVowel;
  if (f.place == Place::kBilabial) return PhoneClass::kBilabial;
  if (f.place == Place::kLabiodental) return PhoneClass::kLabiodental;
  return PhoneClass::kOtherConsonant;
}

std::vector<int> DefaultMouthMarkers(const std::vector<std::string>& names, int upper_lip,
                                     int lower_lip) {
  std::vector<int> out;
  for (size_t m = 0; m < names.size(); ++m) {
    const std::string n = Lower(names[m]);
    const bool by_name =
        n.find("lip") != std::string::npos || n.find("mouth") != std::string::npos ||
        n.find("corner") != std::string::npos || n.find("chin") != std::string::npos;
    const int i = static_cast<int>(m);
    if (by_name || i == upper_lip || i == lower_lip) out.push_back(i);
  }
  return out;
}

Result<std::vector<int>> FindMarkers(const std::vector<std::string>& names,
                                     const std::vector<std::string>& wanted,
                                     std::string_view source) {
  std::vector<int> out;
  for (const auto& w : wanted) {
    const auto it = std::find(names.begin(), names.end(), w);
    if (it == names.end()) {
      return NotFoundError("marker '" + w + "' is not in " + std::string(source) + " (" +
                           std::to_string(names.size()) + " markers)");
    }
    out.push_back(static_cast<int>(it - names.begin()));
  }
  return out;
}

Eigen::VectorXd LipAperture(const Eigen::MatrixXd& frames, int upper_lip, int lower_lip,
                            int vertical_axis) {
  return frames.col(3 * upper_lip + vertical_axis) - frames.col(3 * lower_lip + vertical_axis);
}

double PearsonCorrelation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() < 2) return kNaN;
  const Eigen::ArrayXd da = a.array() - a.mean(), db = b.array() - b.mean();
  const double saa = (da * da).sum(), sbb = (db * db).sum();
  // Relative tests so that float noise on a constant prediction does not count as variance.
  const double scale_a = a.squaredNorm() + 1e-300, scale_b = b.squaredNorm() + 1e-300;
  if (saa <= 1e-24 * scale_a || sbb <= 1e-24 * scale_b) return kNaN;
  return (da * db).sum() / std::sqrt(saa * sbb);
}

std::vector<int> FramePhones(const std::vector<TimedPhone>& phones, FrameRate rate, int frames) {
  std::vector<int> out(static_cast<size_t>(std::max(frames, 0)), -1);
  size_t p = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = rate.FrameSeconds(f);
    while (p < phones.size() && TicksToSeconds(phones[p].end) <= t) ++p;
    if (p < phones.size() && TicksToSeconds(phones[p].start) <= t) {
      out[static_cast<size_t>(f)] = static_cast<int>(p);
    }
  }
  return out;
}

Status TrackMetrics::Add(const std::string& id, const Eigen::MatrixXd& real,
                         const Eigen::MatrixXd& predicted, const FrameLayout& layout,
                         const std::vector<TimedPhone>& phones, const PhoneSet& phone_set,
                         FrameRate rate) {
  if (real.rows() != predicted.rows() || real.cols() != predicted.cols()) {
    return InvalidArgumentError(id + ": real and predicted frames differ in shape");
  }
  const int markers = static_cast<int>(real.cols() / 3);
  const auto inside = [markers](int m) { return m >= 0 && m < markers; };
  if (!inside(layout.upper_lip) || !inside(layout.lower_lip) || layout.vertical_axis < 0 ||
      layout.vertical_axis > 2 ||
      !std::all_of(layout.mouth_markers.begin(), layout.mouth_markers.end(), inside)) {
    return InvalidArgumentError(id + ": marker layout outside the frame");
  }
  const Eigen::MatrixXd real_mouth = MarkerColumns(real, layout.mouth_markers);
  const Eigen::MatrixXd pred_mouth = MarkerColumns(predicted, layout.mouth_markers);
  const Eigen::VectorXd ra =
      LipAperture(real, layout.upper_lip, layout.lower_lip, layout.vertical_axis);
  const Eigen::VectorXd pa =
      LipAperture(predicted, layout.upper_lip, layout.lower_lip, layout.vertical_axis);

  UtteranceScore score;
  score.id = id;
  score.frames = real.rows();
  const ErrorSums e_all = SquaredError(real, predicted),
                  e_mouth = SquaredError(real_mouth, pred_mouth);
  const ErrorSums e_ap = {(ra - pa).squaredNorm(), ra.size()};
  score.rmse_mm = e_all.Rmse();
  score.mouth_rmse_mm = e_mouth.Rmse();
  score.aperture_rmse_mm = e_ap.Rmse();
  score.aperture_correlation = PearsonCorrelation(ra, pa);
  all.Add(e_all);
  mouth.Add(e_mouth);
  aperture.Add(e_ap);
  utterances.push_back(score);
  real_aperture_.insert(real_aperture_.end(), ra.data(), ra.data() + ra.size());
  predicted_aperture_.insert(predicted_aperture_.end(), pa.data(), pa.data() + pa.size());

  const std::vector<int> in_phone = FramePhones(phones, rate, static_cast<int>(real.rows()));
  for (Eigen::Index f = 0; f < real.rows(); ++f) {
    const int p = in_phone[static_cast<size_t>(f)];
    if (p < 0) continue;
    const PhoneFeatures& feat = phone_set.phone(phones[static_cast<size_t>(p)].phone).features;
    const ErrorSums fa = {(real.row(f) - predicted.row(f)).squaredNorm(), real.cols()};
    const ErrorSums fm = {(real_mouth.row(f) - pred_mouth.row(f)).squaredNorm(), real_mouth.cols()};
    for (ClassErrors* c :
         {&by_class[static_cast<size_t>(ClassOfPhone(feat))],
          feat.kind == PhoneKind::kConsonant ? &by_place[static_cast<size_t>(feat.place)]
                                             : nullptr}) {
      if (!c) continue;
      ++c->frames;
      c->all.Add(fa);
      c->mouth.Add(fm);
    }
  }
  return Status::Ok();
}

double TrackMetrics::PooledApertureCorrelation() const {
  const auto n = static_cast<Eigen::Index>(real_aperture_.size());
  return PearsonCorrelation(Eigen::Map<const Eigen::VectorXd>(real_aperture_.data(), n),
                            Eigen::Map<const Eigen::VectorXd>(predicted_aperture_.data(), n));
}

double TrackMetrics::RealApertureMean() const {
  if (real_aperture_.empty()) return kNaN;
  double sum = 0;
  for (double v : real_aperture_) sum += v;
  return sum / static_cast<double>(real_aperture_.size());
}

double TrackMetrics::RealApertureSd() const {
  if (real_aperture_.size() < 2) return kNaN;
  const double mean = RealApertureMean();
  double ss = 0;
  for (double v : real_aperture_) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(real_aperture_.size() - 1));
}

double TrackMetrics::MeanApertureCorrelation() const {
  if (utterances.empty()) return kNaN;
  double sum = 0;
  for (const auto& u : utterances) sum += u.aperture_correlation;  // NaN propagates
  return sum / static_cast<double>(utterances.size());
}

}  // namespace lipcart
