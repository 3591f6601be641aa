#include "lipcart/trainer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "lipcart/events.h"
#include "lipcart/exclusion.h"

namespace lipcart {
namespace {

// Back-off classes, most specific first, for phones with fewer than min_leaf targets.
std::vector<std::pair<std::string, std::function<bool(const PhoneFeatures&)>>> BackoffChain(
    const PhoneFeatures& f) {
  std::vector<std::pair<std::string, std::function<bool(const PhoneFeatures&)>>> chain;
  if (f.kind == PhoneKind::kConsonant) {
    const Place place = f.place;
    chain.emplace_back(std::string("~") + PlaceName(place), [place](const PhoneFeatures& g) {
      return g.kind == PhoneKind::kConsonant && g.place == place;
    });
    chain.emplace_back("~Consonant",
                       [](const PhoneFeatures& g) { return g.kind == PhoneKind::kConsonant; });
  } else if (f.kind == PhoneKind::kVowel) {
    const bool rounded = f.rounded;
    chain.emplace_back(rounded ? "~Rounded-Vowel" : "~Unrounded-Vowel",
                       [rounded](const PhoneFeatures& g) {
                         return g.kind == PhoneKind::kVowel && g.rounded == rounded;
                       });
    chain.emplace_back("~Vowel",
                       [](const PhoneFeatures& g) { return g.kind == PhoneKind::kVowel; });
  }
  if (f.kind != PhoneKind::kSilence) {
    // Silence is not speech: a sparse silence falls straight back to everything.
    chain.emplace_back("~Speech",
                       [](const PhoneFeatures& g) { return g.kind != PhoneKind::kSilence; });
  }
  chain.emplace_back("~All", [](const PhoneFeatures&) { return true; });
  return chain;
}

// The KLT coefficients at fractional frame position `pos` (linear between frames).
Eigen::VectorXd CoefficientsAt(const Eigen::MatrixXd& coeffs, double pos) {
  const double clamped = std::clamp(pos, 0.0, static_cast<double>(coeffs.rows() - 1));
  const auto f0 = static_cast<Eigen::Index>(std::floor(clamped));
  const Eigen::Index f1 = std::min<Eigen::Index>(f0 + 1, coeffs.rows() - 1);
  const double w = clamped - static_cast<double>(f0);
  return ((1 - w) * coeffs.row(f0) + w * coeffs.row(f1)).transpose();
}

struct TreeJob {
  std::string name;
  std::vector<PhoneId> serves;
  std::vector<const PhoneTarget*> targets;
};

}  // namespace

std::vector<int> KltUtterances(int num_utterances, double fraction) {
  std::vector<int> out;
  for (int i = 0; i < num_utterances; ++i) {
    if (std::floor((i + 1) * fraction + 1e-9) > std::floor(i * fraction + 1e-9)) out.push_back(i);
  }
  if (out.empty() && num_utterances > 0) out.push_back(0);
  return out;
}

std::vector<PhoneTarget> ExtractTargets(const Corpus& corpus, const Klt& klt,
                                        const TrainingOptions& options, PhoneId silence) {
  std::vector<PhoneTarget> out;
  const double rate = corpus.frame_rate.hz();
  for (size_t u = 0; u < corpus.utterances.size(); ++u) {
    const Utterance& utt = corpus.utterances[u];
    const Eigen::MatrixXd coeffs = klt.Project(utt.track.positions);
    const int frames = utt.track.num_frames();
    const int axis = corpus.vertical_axis;
    const Eigen::VectorXd upper = utt.track.positions.col(3 * corpus.upper_lip + axis);
    const Eigen::VectorXd lower = utt.track.positions.col(3 * corpus.lower_lip + axis);
    const auto up_ext = FindExtrema(upper.data(), frames, options.min_event_excursion_mm);
    const auto lo_ext = FindExtrema(lower.data(), frames, options.min_event_excursion_mm);
    for (size_t i = 0; i < utt.phones.size(); ++i) {
      const TimedPhone& p = utt.phones[i];
      // A phone touching an excluded span has no trustworthy target; its neighbours keep it
      // as their context.
      if (OverlapsExcluded(utt, p.start, p.end)) continue;
      const double start = TicksToSeconds(p.start), end = TicksToSeconds(p.end);
      // Frames whose time lies in [start, end).
      const auto first = static_cast<int32_t>(std::ceil(start * rate - 1e-9));
      const auto last = static_cast<int32_t>(std::ceil(end * rate - 1e-9)) - 1;
      PhoneTarget t;
      t.phone = p.phone;
      t.left = i > 0 ? utt.phones[i - 1].phone : silence;
      t.right = i + 1 < utt.phones.size() ? utt.phones[i + 1].phone : silence;
      t.utterance = static_cast<int32_t>(u);
      t.value.resize(klt.dims() + 1);
      // Labels may end a sample past the track; search the frames that exist.
      const int32_t last_frame = std::min(last, frames - 1);
      const auto event = first <= last_frame
                             ? ChooseEvent(up_ext, lo_ext, first, last_frame, options.event_rule)
                             : std::nullopt;
      if (event) {
        t.from_event = true;
        t.value.head(klt.dims()) = coeffs.row(*event).transpose();
        t.value(klt.dims()) =
            std::clamp((corpus.frame_rate.FrameSeconds(*event) - start) / (end - start), 0.0, 1.0);
      } else {
        t.from_event = false;
        t.value.head(klt.dims()) = CoefficientsAt(coeffs, 0.5 * (start + end) * rate);
        t.value(klt.dims()) = 0.5;
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

Result<Model> Train(const Corpus& corpus, const PhoneSet& phones, const QuestionSet& questions,
                    const TrainingOptions& options, int threads) {
  const auto started = std::chrono::steady_clock::now();
  if (corpus.utterances.empty()) return InvalidArgumentError("corpus has no utterances");
  if (!(options.klt_fraction > 0 && options.klt_fraction <= 1)) {
    return InvalidArgumentError("--klt-fraction must be in (0, 1]");
  }
  if (!(options.time_scale > 0) || !std::isfinite(options.time_scale)) {
    return InvalidArgumentError("time scale must be finite and > 0");
  }
  if (options.tree.min_leaf < 1) return InvalidArgumentError("--min-leaf must be at least 1");
  for (const auto& q : questions) {
    if (q.members.size() != static_cast<size_t>(phones.size())) {
      return InvalidArgumentError("question '" + q.name + "' was built for another phone set");
    }
  }
  for (const auto& u : corpus.utterances) {
    for (size_t i = 0; i < u.phones.size(); ++i) {
      if (u.phones[i].phone < 0 || u.phones[i].phone >= phones.size()) {
        return InvalidArgumentError(u.id + ": phone " + std::to_string(i) + " has id " +
                                    std::to_string(u.phones[i].phone) + ", outside the phone set");
      }
    }
  }
  const int input_dims = static_cast<int>(corpus.marker_names.size()) * 3;
  if (options.dims < 1 || options.dims > input_dims) {
    return InvalidArgumentError("--dims " + std::to_string(options.dims) + " is outside [1, " +
                                std::to_string(input_dims) + "] for " +
                                std::to_string(corpus.marker_names.size()) + " markers");
  }

  Model model;
  model.frame_rate = corpus.frame_rate;
  model.marker_names = corpus.marker_names;
  model.phones = phones;
  model.questions = questions;
  model.training = options;
  model.training.frame_rate = corpus.frame_rate;
  model.training.vertical_axis = corpus.vertical_axis;
  model.training.upper_lip = corpus.marker_names[static_cast<size_t>(corpus.upper_lip)];
  model.training.lower_lip = corpus.marker_names[static_cast<size_t>(corpus.lower_lip)];

  // KLT on a deterministic, evenly spread share of the utterances (paper, section 3).
  const auto klt_set =
      KltUtterances(static_cast<int>(corpus.utterances.size()), options.klt_fraction);
  // Frames in excluded spans (long gaps, expressions) stay out of the fit.
  std::vector<std::vector<bool>> kept;
  Eigen::Index klt_rows = 0;
  for (int u : klt_set) {
    kept.push_back(KeptFrames(corpus.utterances[static_cast<size_t>(u)], corpus.frame_rate));
    klt_rows += std::count(kept.back().begin(), kept.back().end(), true);
  }
  if (klt_rows == 0) return InvalidArgumentError("every KLT frame is in an excluded span");
  Eigen::MatrixXd klt_frames(klt_rows, input_dims);
  Eigen::Index row = 0;
  for (size_t i = 0; i < klt_set.size(); ++i) {
    const auto& pos = corpus.utterances[static_cast<size_t>(klt_set[i])].track.positions;
    for (Eigen::Index f = 0; f < pos.rows(); ++f) {
      if (kept[i][static_cast<size_t>(f)]) klt_frames.row(row++) = pos.row(f);
    }
  }
  LIPCART_ASSIGN_OR_RETURN(model.klt, FitKlt(klt_frames, options.dims));
  klt_frames.resize(0, 0);

  const std::vector<PhoneTarget> targets =
      ExtractTargets(corpus, model.klt, options, phones.silence());

  // One job per phone with enough targets; the others share back-off trees.
  std::vector<std::vector<const PhoneTarget*>> by_phone(static_cast<size_t>(phones.size()));
  for (const auto& t : targets) by_phone[static_cast<size_t>(t.phone)].push_back(&t);
  std::vector<TreeJob> jobs;
  model.tree_for_phone.assign(static_cast<size_t>(phones.size()), -1);
  const auto min_leaf = static_cast<size_t>(options.tree.min_leaf);
  for (PhoneId p = 0; p < phones.size(); ++p) {
    if (by_phone[static_cast<size_t>(p)].size() < min_leaf) continue;
    model.tree_for_phone[static_cast<size_t>(p)] = static_cast<int32_t>(jobs.size());
    jobs.push_back({phones.name(p), {p}, by_phone[static_cast<size_t>(p)]});
  }
  for (PhoneId p = 0; p < phones.size(); ++p) {
    if (model.tree_for_phone[static_cast<size_t>(p)] >= 0) continue;
    for (const auto& [name, member] : BackoffChain(phones.phone(p).features)) {
      // Init-capture: clang 14 (the fuzz build) cannot capture a structured binding.
      const auto existing = std::find_if(jobs.begin(), jobs.end(),
                                         [&n = name](const TreeJob& j) { return j.name == n; });
      if (existing != jobs.end()) {
        model.tree_for_phone[static_cast<size_t>(p)] =
            static_cast<int32_t>(existing - jobs.begin());
        break;
      }
      TreeJob job{name, {}, {}};
      for (PhoneId q = 0; q < phones.size(); ++q) {
        if (!member(phones.phone(q).features)) continue;
        job.serves.push_back(q);
        for (const auto* t : by_phone[static_cast<size_t>(q)]) job.targets.push_back(t);
      }
      if (job.targets.size() < min_leaf) continue;
      model.tree_for_phone[static_cast<size_t>(p)] = static_cast<int32_t>(jobs.size());
      jobs.push_back(std::move(job));
      break;
    }
    if (model.tree_for_phone[static_cast<size_t>(p)] < 0) {
      return InvalidArgumentError("corpus has only " + std::to_string(targets.size()) +
                                  " phone targets, fewer than --min-leaf " +
                                  std::to_string(options.tree.min_leaf));
    }
  }

  // Grow the trees in parallel; each job writes only its own slot.
  const int k = model.klt.dims();
  std::vector<Result<Tree>> grown(jobs.size(), Result<Tree>(InternalError("not grown")));
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t j = next++; j < jobs.size(); j = next++) {
      const TreeJob& job = jobs[j];
      TreeTrainingData data;
      data.targets.resize(static_cast<Eigen::Index>(job.targets.size()), k + 1);
      for (size_t i = 0; i < job.targets.size(); ++i) {
        data.targets.row(static_cast<Eigen::Index>(i)) = job.targets[i]->value.transpose();
        data.left.push_back(job.targets[i]->left);
        data.right.push_back(job.targets[i]->right);
      }
      data.targets.col(k) *= options.time_scale;
      grown[j] = GrowTree(data, questions, options.tree, options.time_scale);
      if (grown[j].ok()) {
        grown[j]->name = job.name;
        grown[j]->serves = job.serves;
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned n_threads =
      std::min<unsigned>(threads > 0 ? static_cast<unsigned>(threads) : hw,
                         static_cast<unsigned>(std::max<size_t>(1, jobs.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (auto& g : grown) {
    if (!g.ok()) return g.status();
    model.trees.push_back(std::move(g).value());
  }

  model.summary.utterances = static_cast<int64_t>(corpus.utterances.size());
  model.summary.frames = corpus.num_frames();
  model.summary.phones = static_cast<int64_t>(targets.size());
  model.summary.phones_with_event = std::count_if(
      targets.begin(), targets.end(), [](const PhoneTarget& t) { return t.from_event; });
  model.summary.klt_utterances = static_cast<int64_t>(klt_set.size());
  model.summary.klt_frames = klt_rows;
  model.summary.corpus_hash = corpus.Hash();
  model.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  LIPCART_RETURN_IF_ERROR(model.Validate().WithContext("trained model failed validation"));
  return model;
}

}  // namespace lipcart
