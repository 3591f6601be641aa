#include "train_conditioning.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "lipcart/evaluation.h"
#include "lipcart/exclusion.h"
#include "lipcart/labels.h"

namespace lipcart::cli {
namespace {

std::string TrcPath(const std::string& dir, const Utterance& u) {
  return (std::filesystem::path(dir) / (u.id + ".trc")).string();
}

// Gaps the loader found: filled ones summed, long ones warned about one by one.
void ReportGaps(const Corpus& corpus, const std::string& dir) {
  int64_t filled = 0, filled_samples = 0, long_gaps = 0;
  for (const auto& u : corpus.utterances) {
    for (const MarkerGap& g : u.gaps) {
      if (g.filled) {
        ++filled;
        filled_samples += g.samples();
        continue;
      }
      ++long_gaps;
      std::fprintf(stderr,
                   "warning: %s: marker %s missing from %.3f s to %.3f s (%d samples, longer "
                   "than --max-gap); phones overlapping it are left out of training\n",
                   TrcPath(dir, u).c_str(), g.marker.c_str(), g.start_s, g.end_s, g.samples());
    }
  }
  std::printf("gaps: %lld filled (%lld samples), %lld too long and excluded\n",
              static_cast<long long>(filled), static_cast<long long>(filled_samples),
              static_cast<long long>(long_gaps));
}

// The head motion that --rigid removed: per utterance when there are few, else a summary;
// and a warning for each "rigid" marker that moves against the others.
void ReportHead(const Corpus& corpus, const StabilisationReport& r, const ConditioningOptions& c) {
  double rot = 0, trans = 0, max_rot = 0, max_trans = 0;
  const auto& motion = r.motion;
  for (size_t i = 0; i < motion.size(); ++i) {
    if (motion.size() <= 20) {
      std::printf("  head motion %-12s %.3f deg, %.3f mm RMS\n", corpus.utterances[i].id.c_str(),
                  motion[i].rms_rotation_deg, motion[i].rms_translation_mm);
    }
    rot += motion[i].rms_rotation_deg;
    trans += motion[i].rms_translation_mm;
    max_rot = std::max(max_rot, motion[i].rms_rotation_deg);
    max_trans = std::max(max_trans, motion[i].rms_translation_mm);
  }
  const double n = static_cast<double>(std::max<size_t>(1, motion.size()));
  std::printf(
      "head motion removed (RMS per utterance): rotation mean %.3f max %.3f deg, "
      "translation mean %.3f max %.3f mm\n",
      rot / n, max_rot, trans / n, max_trans);
  std::string spread;
  for (size_t i = 0; i < c.rigid.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.3f", i ? ", " : "", c.rigid[i].c_str(), r.spread_mm[i]);
    spread += buf;
  }
  std::printf("rigid marker spread after alignment (mm RMS): %s\n", spread.c_str());
  for (const NotRigid& bad : r.not_rigid) {
    std::fprintf(stderr,
                 "warning: --rigid marker %s is not rigid: it strays %.3f mm RMS from the head "
                 "frame after alignment (tolerance %.3f mm, --rigid-tolerance; the others "
                 "were checked without it); leave it out of --rigid\n",
                 bad.marker.c_str(), bad.spread_mm, c.rigid_tolerance_mm);
  }
}

// Scores the stretches against <id>.expr ground truth when every utterance has one.
void ReportScreenTruth(const Corpus& corpus, const std::string& dir,
                       const std::vector<ExpressionStretch>& stretches, double margin_s) {
  std::vector<std::vector<LabelledSpan>> truth, found(corpus.utterances.size()),
      excluded(corpus.utterances.size());
  for (const auto& u : corpus.utterances) {
    const auto path = std::filesystem::path(dir) / (u.id + ".expr");
    if (!std::filesystem::exists(path)) return;
    auto text = ReadTextFile(path);
    if (!text.ok()) return;
    auto spans = ParseExpressionSpans(*text, path.string());
    if (!spans.ok()) {
      std::fprintf(stderr, "warning: %s\n", spans.status().ToString().c_str());
      return;
    }
    truth.push_back(std::move(spans).value());
  }
  const auto margin = static_cast<Ticks>(margin_s * kTicksPerSecond);
  for (const auto& s : stretches) {
    found[size_t(s.utterance)].push_back({s.start, s.end, "flagged"});
    excluded[size_t(s.utterance)].push_back(
        {std::max<Ticks>(0, s.start - margin), s.end + margin, "excluded"});
  }
  const DetectionScore d = ScoreDetections(found, truth, corpus.frame_rate);
  const DetectionScore e = ScoreDetections(excluded, truth, corpus.frame_rate);
  std::printf(
      "screening against <id>.expr: %d true spans; stretches precision %.3f (%d/%d), recall "
      "%.3f (%d/%d); frames flagged precision %.3f recall %.3f; frames excluded precision %.3f "
      "recall %.3f\n",
      d.truth, d.precision(), d.detected_hits, d.detected, d.recall(), d.truth_found, d.truth,
      d.frame_precision(), d.frame_recall(), e.frame_precision(), e.frame_recall());
}

Status Screen(const ConditioningOptions& c, const std::string& dir, const PhoneSet& phones,
              const QuestionSet& questions, const TrainingOptions& options, int threads,
              Corpus* corpus) {
  if (!c.screen.markers.empty()) {  // fail before the long part
    LIPCART_RETURN_IF_ERROR(
        FindMarkers(corpus->marker_names, c.screen.markers, "the corpus (--screen-markers)")
            .status());
  }
  // The first model stands for speech-driven motion, smiles and all.
  auto first = Train(*corpus, phones, questions, options, threads);
  if (!first.ok()) return first.status().WithContext("expression screening (first model)");
  auto speech = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*first));
  LIPCART_ASSIGN_OR_RETURN(auto stretches, ScreenExpressions(speech, *corpus, c.screen));
  for (const auto& s : stretches) {
    const Utterance& u = corpus->utterances[size_t(s.utterance)];
    std::printf("  expression %-12s %.3f-%.3f s, residual up to %.2f mm\n", u.id.c_str(),
                TicksToSeconds(s.start), TicksToSeconds(s.end), s.peak_mm);
  }
  const ExclusionTotals before = CountExclusions(*corpus);
  ExcludeExpressions(stretches, c.screen.margin_s, corpus);
  const ExclusionTotals after = CountExclusions(*corpus);
  std::printf(
      "expression screening (threshold %.2f mm): %zu stretches, %lld phones and %lld frames "
      "excluded\n",
      c.screen.threshold_mm, stretches.size(),
      static_cast<long long>(after.excluded_phones - before.excluded_phones),
      static_cast<long long>(after.excluded_frames - before.excluded_frames));
  ReportScreenTruth(*corpus, dir, stretches, c.screen.margin_s);
  return Status::Ok();
}

}  // namespace

Status ConditionCorpus(const ConditioningOptions& c, const std::string& corpus_dir,
                       const PhoneSet& phones, const QuestionSet& questions,
                       const TrainingOptions& options, int threads, Corpus* corpus,
                       HeadFrame* head) {
  std::printf("corpus conditioning\n");
  ReportGaps(*corpus, corpus_dir);
  *head = HeadFrame{};
  if (!c.rigid.empty()) {
    auto r = StabiliseCorpus(c.rigid, corpus, head, c.rigid_tolerance_mm);
    if (!r.ok()) return r.status().WithContext("--rigid");
    ReportHead(*corpus, *r, c);
  }
  if (c.screen.enabled) {
    LIPCART_RETURN_IF_ERROR(CheckExcludedShare(*corpus, c.max_excluded));
    LIPCART_RETURN_IF_ERROR(Screen(c, corpus_dir, phones, questions, options, threads, corpus));
  }
  LIPCART_RETURN_IF_ERROR(CheckExcludedShare(*corpus, c.max_excluded));
  const ExclusionTotals t = CountExclusions(*corpus);
  std::printf(
      "excluded from training: %lld spans, %lld of %lld phones, %lld of %lld frames (%.2f%%)\n",
      static_cast<long long>(t.spans), static_cast<long long>(t.excluded_phones),
      static_cast<long long>(t.phones), static_cast<long long>(t.excluded_frames),
      static_cast<long long>(t.frames), 100.0 * t.excluded_share());
  return Status::Ok();
}

}  // namespace lipcart::cli
