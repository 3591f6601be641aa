#include "lipcart/corpus.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "lipcart/resample.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

uint64_t Fnv(uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

bool HasSuffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Reorders the track's markers into `names`; names a missing marker.
Status ReorderMarkers(const std::vector<std::string>& names, const std::string& source,
                      MarkerTrack* track) {
  if (track->marker_names == names) return Status::Ok();
  Eigen::MatrixXd reordered(track->num_frames(), static_cast<Eigen::Index>(3 * names.size()));
  for (size_t m = 0; m < names.size(); ++m) {
    const int src = track->FindMarker(names[m]);
    if (src < 0) {
      return InvalidArgumentError(source + ": marker '" + names[m] +
                                  "' is missing (other utterances of the corpus have it)");
    }
    reordered.middleCols(static_cast<Eigen::Index>(3 * m), 3) =
        track->positions.middleCols(3 * src, 3);
  }
  if (track->marker_names.size() != names.size()) {
    for (const auto& n : track->marker_names) {
      if (std::find(names.begin(), names.end(), n) == names.end()) {
        return InvalidArgumentError(source + ": marker '" + n +
                                    "' is not in the other utterances of the corpus");
      }
    }
  }
  track->marker_names = names;
  track->positions = std::move(reordered);
  return Status::Ok();
}

}  // namespace

bool IsTestUtterance(const std::string& id) {
  size_t end = id.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(id[end - 1]))) --end;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(id[begin - 1]))) --begin;
  if (begin == end) return false;
  // Divisibility by 5 only depends on the last digit, so any length of digits works.
  const char last = id[end - 1];
  return last == '0' || last == '5';
}

int64_t Corpus::num_frames() const {
  int64_t n = 0;
  for (const auto& u : utterances) n += u.track.num_frames();
  return n;
}

int64_t Corpus::num_phones() const {
  int64_t n = 0;
  for (const auto& u : utterances) n += static_cast<int64_t>(u.phones.size());
  return n;
}

uint64_t Corpus::Hash() const {
  uint64_t h = 14695981039346656037ull;
  for (const auto& name : marker_names) h = Fnv(h, name.data(), name.size() + 1);
  for (const auto& u : utterances) {
    h = Fnv(h, u.id.data(), u.id.size() + 1);
    h = Fnv(h, u.track.positions.data(),
            static_cast<size_t>(u.track.positions.size()) * sizeof(double));
    for (const auto& p : u.phones) {
      h = Fnv(h, &p.phone, sizeof p.phone);
      h = Fnv(h, &p.start, sizeof p.start);
      h = Fnv(h, &p.end, sizeof p.end);
    }
  }
  return h;
}

Result<std::vector<TimedPhone>> LabelsToPhones(const std::vector<LabelSegment>& labels,
                                               const PhoneSet& phones, std::string_view source) {
  std::vector<TimedPhone> out;
  out.reserve(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    const LabelSegment& seg = labels[i];
    const std::string where = std::string(source) + ":" + std::to_string(seg.line) + ": ";
    const auto id = phones.Find(seg.label);
    if (!id) {
      return InvalidArgumentError(where + "unknown phone '" + seg.label + "'");
    }
    if (seg.end <= seg.start) return InvalidArgumentError(where + "end is not after start");
    if (i > 0 && seg.start != labels[i - 1].end) {
      return InvalidArgumentError(where + (seg.start < labels[i - 1].end
                                               ? "overlaps or precedes the previous label"
                                               : "leaves a gap after the previous label"));
    }
    out.push_back({*id, seg.start, seg.end});
  }
  if (out.empty()) return InvalidArgumentError(std::string(source) + ": no labels");
  return out;
}

Result<Utterance> LoadUtterance(const std::filesystem::path& trc_path,
                                const std::filesystem::path& label_path, const PhoneSet& phones,
                                const CorpusOptions& options) {
  LIPCART_ASSIGN_OR_RETURN(MarkerTrack raw, ReadTrcFile(trc_path));
  auto gaps = FillGaps(&raw, options.gaps);
  if (!gaps.ok()) return gaps.status().WithContext(trc_path.string());
  const std::string label_name = label_path.string();
  std::vector<LabelSegment> labels;
  if (HasSuffix(label_name, ".TextGrid") || HasSuffix(label_name, ".textgrid")) {
    LIPCART_ASSIGN_OR_RETURN(labels, ReadTextGridFile(label_path));
  } else {
    LIPCART_ASSIGN_OR_RETURN(labels, ReadHtkLabelFile(label_path));
  }
  LIPCART_ASSIGN_OR_RETURN(auto timed, LabelsToPhones(labels, phones, label_name));
  const double track_end = (raw.num_frames() - 1) / raw.rate_hz;
  // A sample stands for the interval up to the next one, so labels may end one period late.
  const double tolerance = std::max(options.label_tolerance_s, 1.0 / raw.rate_hz);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (TicksToSeconds(labels[i].end) > track_end + tolerance) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    ":%d: label ends at %.4f s, beyond the track (%s ends at %.4f s)",
                    labels[i].line, TicksToSeconds(labels[i].end),
                    trc_path.filename().string().c_str(), track_end);
      return InvalidArgumentError(label_name + buf);
    }
  }
  LIPCART_ASSIGN_OR_RETURN(MarkerTrack track, ResampleTrack(raw, options.frame_rate));
  Utterance u;
  u.id = trc_path.stem().string();
  u.track = std::move(track);
  u.phones = std::move(timed);
  // The resampler reads one sample beyond each side (more when it low-passes first).
  const double reach_s =
      1.0 / raw.rate_hz +
      (raw.rate_hz > options.frame_rate.hz() ? 2.0 / options.frame_rate.hz() : 0);
  for (const MarkerGap& g : *gaps) {
    if (g.filled) continue;
    const auto ticks = [](double s) {
      return static_cast<Ticks>(std::llround(s * static_cast<double>(kTicksPerSecond)));
    };
    u.excluded.push_back(
        {ticks(std::max(0.0, g.start_s - reach_s)), ticks(g.end_s + reach_s),
         "marker " + g.marker + " missing for " + std::to_string(g.samples()) + " samples"});
  }
  u.gaps = std::move(gaps).value();
  return u;
}

Result<Corpus> MakeCorpus(std::vector<Utterance> utterances, const CorpusOptions& options) {
  if (utterances.empty()) return InvalidArgumentError("corpus has no utterances");
  if (options.vertical_axis < 0 || options.vertical_axis > 2) {
    return InvalidArgumentError("vertical axis must be 0 (x), 1 (y) or 2 (z)");
  }
  std::sort(utterances.begin(), utterances.end(),
            [](const Utterance& a, const Utterance& b) { return a.id < b.id; });
  Corpus corpus;
  corpus.frame_rate = options.frame_rate;
  corpus.vertical_axis = options.vertical_axis;
  corpus.marker_names = utterances.front().track.marker_names;
  for (size_t i = 1; i < utterances.size(); ++i) {
    if (utterances[i].id == utterances[i - 1].id) {
      return InvalidArgumentError("utterance id '" + utterances[i].id + "' appears twice");
    }
  }
  for (auto& u : utterances) {
    const std::string trc = u.id + ".trc";
    if (u.track.positions.cols() != 3 * static_cast<Eigen::Index>(u.track.marker_names.size())) {
      return InvalidArgumentError(trc + ": " + std::to_string(u.track.positions.cols()) +
                                  " columns for " + std::to_string(u.track.marker_names.size()) +
                                  " markers");
    }
    if (std::abs(u.track.rate_hz - options.frame_rate.hz()) > 1e-9 * options.frame_rate.hz()) {
      return InvalidArgumentError(trc + ": track is at " + std::to_string(u.track.rate_hz) +
                                  " Hz, not the corpus rate (resample it first)");
    }
    for (size_t i = 0; i < u.phones.size(); ++i) {
      const TimedPhone& p = u.phones[i];
      if (p.end <= p.start || (i > 0 && p.start != u.phones[i - 1].end)) {
        return InvalidArgumentError(u.id + ": phone " + std::to_string(i) +
                                    " is empty or not contiguous with the previous one");
      }
    }
    LIPCART_RETURN_IF_ERROR(ReorderMarkers(corpus.marker_names, trc, &u.track));
  }
  const auto find = [&](const std::string& name, const char* flag) -> Result<int> {
    const auto it = std::find(corpus.marker_names.begin(), corpus.marker_names.end(), name);
    if (it == corpus.marker_names.end()) {
      return NotFoundError("lip marker '" + name + "' (" + flag + ") is not in the corpus (" +
                           utterances.front().id + ".trc has " +
                           std::to_string(corpus.marker_names.size()) + " markers)");
    }
    return static_cast<int>(it - corpus.marker_names.begin());
  };
  LIPCART_ASSIGN_OR_RETURN(corpus.upper_lip, find(options.upper_lip, "--upper-lip"));
  LIPCART_ASSIGN_OR_RETURN(corpus.lower_lip, find(options.lower_lip, "--lower-lip"));
  corpus.utterances = std::move(utterances);
  return corpus;
}

Result<StabilisationReport> StabiliseCorpus(const std::vector<std::string>& rigid_markers,
                                            Corpus* corpus, HeadFrame* frame,
                                            double rigid_tolerance_mm) {
  const auto& names = corpus->marker_names;
  for (const auto& r : rigid_markers) {
    if (std::find(names.begin(), names.end(), r) == names.end()) {
      std::string some;
      for (size_t i = 0; i < names.size() && i < 6; ++i) some += (i ? ", " : "") + names[i];
      return NotFoundError("rigid marker '" + r + "' is not a corpus marker (" +
                           std::to_string(names.size()) + " markers: " + some +
                           (names.size() > 6 ? ", ..." : "") + ")");
    }
  }
  std::vector<const MarkerTrack*> tracks;
  for (const auto& u : corpus->utterances) tracks.push_back(&u.track);
  LIPCART_ASSIGN_OR_RETURN(*frame, FitHeadFrame(tracks, rigid_markers));
  StabilisationReport report;
  LIPCART_ASSIGN_OR_RETURN(report.spread_mm, RigidMarkerSpread(*frame, tracks));
  if (*std::max_element(report.spread_mm.begin(), report.spread_mm.end()) > rigid_tolerance_mm) {
    LIPCART_ASSIGN_OR_RETURN(report.not_rigid,
                             FindNotRigidMarkers(tracks, rigid_markers, rigid_tolerance_mm));
  }
  for (auto& u : corpus->utterances) {
    LIPCART_ASSIGN_OR_RETURN(auto m, StabiliseTrack(*frame, &u.track));
    report.motion.push_back(m);
  }
  return report;
}

Status StabiliseCorpus(const HeadFrame& frame, Corpus* corpus) {
  for (auto& u : corpus->utterances) {
    auto m = StabiliseTrack(frame, &u.track);
    if (!m.ok()) return m.status().WithContext(u.id + ".trc");
  }
  return Status::Ok();
}

Result<std::vector<Utterance>> LoadUtterances(const std::filesystem::path& dir,
                                              const PhoneSet& phones, const CorpusOptions& options,
                                              bool test_only) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return NotFoundError("corpus directory '" + dir.string() + "' does not exist");
  }
  // id -> (trc, labels)
  std::map<std::string, std::pair<std::filesystem::path, std::filesystem::path>> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const auto& path = entry.path();
    const std::string ext = path.extension().string();
    const std::string id = path.stem().string();
    if (ext == ".trc") {
      files[id].first = path;
    } else if (ext == ".lab" || ext == ".TextGrid" || ext == ".textgrid") {
      if (!files[id].second.empty()) {
        return InvalidArgumentError(
            "utterance '" + id + "' has two label files: " + files[id].second.filename().string() +
            " and " + path.filename().string());
      }
      files[id].second = path;
    }
  }
  if (ec) return IoError("cannot list '" + dir.string() + "': " + ec.message());
  if (files.empty()) {
    return InvalidArgumentError("corpus directory '" + dir.string() +
                                "' has no .trc or .lab/.TextGrid files");
  }
  std::vector<Utterance> utterances;
  for (const auto& [id, pair] : files) {
    if (pair.first.empty()) {
      return InvalidArgumentError(pair.second.string() + ": labels without a track (" + id +
                                  ".trc is missing)");
    }
    if (pair.second.empty()) {
      return InvalidArgumentError(pair.first.string() + ": track without labels (" + id +
                                  ".lab or " + id + ".TextGrid is missing)");
    }
    if (test_only && !IsTestUtterance(id)) continue;
    LIPCART_ASSIGN_OR_RETURN(auto u, LoadUtterance(pair.first, pair.second, phones, options));
    utterances.push_back(std::move(u));
  }
  if (utterances.empty()) {
    return InvalidArgumentError("no test utterances (ids whose number is divisible by 5) in '" +
                                dir.string() + "'; use --split all");
  }
  return utterances;
}

Result<Corpus> LoadCorpus(const std::filesystem::path& dir, const PhoneSet& phones,
                          const CorpusOptions& options) {
  LIPCART_ASSIGN_OR_RETURN(auto utterances, LoadUtterances(dir, phones, options));
  return MakeCorpus(std::move(utterances), options);
}

}  // namespace lipcart
