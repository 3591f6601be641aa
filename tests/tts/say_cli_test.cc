// `lipcart say` end to end with both engines: the files, the timing, the lips, the mp4.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "lipcart/labels.h"
#include "lipcart/phone_set.h"
#include "lipcart/track_json.h"
#include "lipcart/trc.h"
#include "lipcart/tts/wav.h"
#include "say_test_util.h"

namespace lipcart::tts::testing {
namespace {

namespace fs = std::filesystem;

// `lipcart say kSentence` for one engine, run once per build of the CLI: the test processes
// that ctest starts share the result through a directory in the build tree (guarded by a
// lock, reused while it is newer than the CLI).
struct SayRun {
  fs::path dir;
  std::string stdout_text;
};

SayRun SayOnce(const std::string& engine) {
  const fs::path root = fs::path(LIPCART_TEST_WORK_DIR);
  fs::create_directories(root);
  const fs::path dir = root / ("say-" + engine), done = root / ("say-" + engine + ".done");
  const int lock = ::open((root / ("say-" + engine + ".lock")).c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  std::error_code ec;
  SayRun run{dir, ""};
  const bool fresh =
      fs::exists(done, ec) && fs::last_write_time(done, ec) > fs::last_write_time(LIPCART_CLI, ec);
  if (fresh) {
    std::ifstream in(done);
    run.stdout_text.assign(std::istreambuf_iterator<char>(in), {});
  } else {
    fs::remove_all(dir, ec);
    fs::remove(done, ec);
    const ProcessOutput out =
        RunLipcart({"say", kSentence, "--out", dir.string(), "--tts", engine});
    EXPECT_EQ(out.exit_code, 0) << out.stderr_text;
    run.stdout_text = out.stdout_text;
    if (out.exit_code == 0) std::ofstream(done) << out.stdout_text;
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return run;
}

class Say : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { run_ = SayOnce(GetParam()); }
  fs::path File(const char* ext) const { return run_.dir / (std::string("say") + ext); }
  SayRun run_;
};

TEST_P(Say, WritesAWavAnMp4AndEveryTrackFile) {
  for (const char* ext : {".wav", ".lab", ".trc", ".csv", ".json", ".mp4"}) {
    std::error_code ec;
    EXPECT_GT(fs::file_size(File(ext), ec), 100u) << File(ext) << " " << ec.message();
  }
  EXPECT_NE(run_.stdout_text.find(GetParam()), std::string::npos) << run_.stdout_text;
}

TEST_P(Say, FrameTrackCoversTheAudioToWithinOneFrame) {
  auto wav = ReadWavFile(File(".wav"));
  ASSERT_TRUE(wav.ok()) << wav.status().ToString();
  auto track = ReadTrcFile(File(".trc"));
  ASSERT_TRUE(track.ok()) << track.status().ToString();
  EXPECT_EQ(wav->sample_rate_hz, GetParam() == "espeak" ? 22050 : 16000);
  // The track samples [0, audio end]: its last frame is within one frame period of the end.
  const double frame = 1.0 / track->rate_hz;
  const double last_frame_time = (track->num_frames() - 1) * frame;
  const double track_duration = track->num_frames() * frame;
  std::printf("%s: audio %.4f s, %d frames, last frame at %.4f s, track duration %.4f s\n",
              GetParam().c_str(), wav->seconds(), track->num_frames(), last_frame_time,
              track_duration);
  EXPECT_GT(wav->seconds(), 1.5);  // the sentence takes about 2-3 s
  EXPECT_LE(last_frame_time, wav->seconds() + 1e-9);
  EXPECT_GT(last_frame_time, wav->seconds() - frame);
  EXPECT_NEAR(track_duration, wav->seconds(), frame);
  EXPECT_NEAR(track->rate_hz, 60000.0 / 1001.0, 1e-9);
  EXPECT_EQ(track->num_markers(), 58);
}

TEST_P(Say, LabelsAreModelPhonesThatEndAtTheAudioEnd) {
  auto labels = ReadHtkLabelFile(File(".lab"));
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  auto wav = ReadWavFile(File(".wav"));
  ASSERT_TRUE(wav.ok());
  std::string sequence;
  for (const auto& l : *labels) {
    EXPECT_TRUE(DefaultEnglishPhoneSet().Find(l.label).has_value()) << l.label;
    sequence += l.label + " ";
  }
  EXPECT_EQ(labels->front().start, 0);
  EXPECT_NEAR(TicksToSeconds(labels->back().end), wav->seconds(), 1e-6);
  // Every word of the sentence leaves its consonants in order (both engines agree on these).
  std::printf("%s phones: %s\n", GetParam().c_str(), sequence.c_str());
  size_t at = 0;
  for (const char* p : {" b ", " k ", " s ", " l ", " d ", " m ", " p ", " l ", " k ", " s "}) {
    at = (" " + sequence).find(p, at);
    ASSERT_NE(at, std::string::npos) << "missing" << p << "in order";
  }
}

// Bilabials must bring the lips together. The aperture is the distance of the two inner
// midline markers, whose rest gap is about 1 mm and which open to ~10 mm on open vowels; the
// outer UpperLipCenter-LowerLipCenter distance never falls below ~15 mm (the vermilion's
// height, docs/reference-speaker.md), so it could not show a closure.
// Threshold: the minimum aperture inside each b/p/m phone (its lip-closure event) must be
// under 30 % of the median of the vowels' peak apertures in the same utterance (each vowel's
// largest opening; the sentence's vowels range from rounded uw to open ae).
// A model that ignored the bilabials' closure would sit near the neighbours' vowel openings.
TEST_P(Say, LipsCloseOnBilabialStopsAndNasals) {
  auto labels = ReadHtkLabelFile(File(".lab"));
  auto track = ReadTrcFile(File(".trc"));
  ASSERT_TRUE(labels.ok() && track.ok());
  const std::vector<double> aperture = InnerAperture(*track);
  ASSERT_EQ(aperture.size(), static_cast<size_t>(track->num_frames()));
  std::vector<double> vowel_peaks;
  std::vector<std::pair<std::string, double>> closures;
  for (const auto& l : *labels) {
    const auto frames = FramesIn(*track, l.start, l.end);
    if (frames.empty()) continue;
    const auto id = DefaultEnglishPhoneSet().Find(l.label);
    ASSERT_TRUE(id.has_value());
    const PhoneFeatures& f = DefaultEnglishPhoneSet().phone(*id).features;
    double lo = 1e9, hi = -1e9;
    for (int fr : frames) lo = std::min(lo, aperture[fr]), hi = std::max(hi, aperture[fr]);
    if (f.kind == PhoneKind::kVowel) vowel_peaks.push_back(hi);
    if (l.label == "b" || l.label == "m" || l.label == "p") {
      const double mid = aperture[static_cast<size_t>(frames[frames.size() / 2])];
      std::printf("%s %s at %.3f-%.3f s: min aperture %.2f mm, at the middle %.2f mm\n",
                  GetParam().c_str(), l.label.c_str(), TicksToSeconds(l.start),
                  TicksToSeconds(l.end), lo, mid);
      closures.emplace_back(l.label, lo);
    }
  }
  ASSERT_GE(vowel_peaks.size(), 6u);
  std::sort(vowel_peaks.begin(), vowel_peaks.end());
  const double median = vowel_peaks[vowel_peaks.size() / 2];
  std::printf("%s: median vowel peak aperture %.2f mm over %zu vowels; threshold %.2f mm\n",
              GetParam().c_str(), median, vowel_peaks.size(), 0.3 * median);
  EXPECT_GT(median, 4.0);  // the vowels do open the mouth
  int b = 0, m = 0;
  for (const auto& [phone, lo] : closures) {
    b += phone == "b";
    m += phone == "m";
    EXPECT_LT(lo, 0.3 * median) << phone;
  }
  EXPECT_EQ(b, 1);  // "birch"
  EXPECT_EQ(m, 1);  // "smooth"
}

TEST_P(Say, Mp4HasOneVideoAndOneAudioStreamAsLongAsTheWav) {
  auto wav = ReadWavFile(File(".wav"));
  ASSERT_TRUE(wav.ok());
  auto probe = RunProcess({"ffprobe", "-v", "error", "-show_entries",
                           "stream=codec_type,codec_name,duration,width,height,pix_fmt", "-of",
                           "csv=p=0:nk=0", File(".mp4").string()},
                          "", 30.0);
  ASSERT_TRUE(probe.ok()) << probe.status().ToString();
  ASSERT_EQ(probe->exit_code, 0) << probe->stderr_text;
  std::printf("ffprobe:\n%s", probe->stdout_text.c_str());
  std::istringstream lines(probe->stdout_text);
  std::string line;
  int video = 0, audio = 0;
  while (std::getline(lines, line)) {
    std::map<std::string, std::string> kv;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      const size_t eq = field.find('=');
      if (eq != std::string::npos) kv[field.substr(0, eq)] = field.substr(eq + 1);
    }
    const double duration = std::atof(kv["duration"].c_str());
    if (kv["codec_type"] == "video") {
      ++video;
      EXPECT_EQ(kv["codec_name"], "h264");
      EXPECT_EQ(kv["pix_fmt"], "yuv420p");
      EXPECT_EQ(kv["width"], "960");
      EXPECT_EQ(kv["height"], "480");
    } else if (kv["codec_type"] == "audio") {
      ++audio;
      EXPECT_EQ(kv["codec_name"], "aac");
    }
    EXPECT_NEAR(duration, wav->seconds(), 0.1) << line;
  }
  EXPECT_EQ(video, 1);
  EXPECT_EQ(audio, 1);
}

TEST_P(Say, JsonTrackHoldsTheTrcFramesAndTheLabels) {
  auto json = ReadTrackJsonFile(File(".json"));
  ASSERT_TRUE(json.ok()) << json.status().ToString();
  auto trc = ReadTrcFile(File(".trc"));
  auto labels = ReadHtkLabelFile(File(".lab"));
  ASSERT_TRUE(trc.ok() && labels.ok());
  EXPECT_EQ(json->track.marker_names, trc->marker_names);
  ASSERT_EQ(json->track.num_frames(), trc->num_frames());
  EXPECT_LT((json->track.positions - trc->positions).cwiseAbs().maxCoeff(), 1e-5);  // TRC: 6 dp
  ASSERT_EQ(json->phones.size(), labels->size());
  EXPECT_EQ(json->phones.front().phone, labels->front().label);
  EXPECT_NEAR(json->phones.back().end_s, TicksToSeconds(labels->back().end), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Engines, Say, ::testing::Values("espeak", "festival"),
                         [](const auto& param_info) { return param_info.param; });

// --- bad input ---

TEST(SayCli, RejectsEmptyText) {
  const auto out = RunLipcart({"say", "  ", "--out", FreshDir("empty").string()});
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.stderr_text.find("text to say is empty"), std::string::npos) << out.stderr_text;
}

TEST(SayCli, RejectsAnUnknownEngine) {
  const auto out =
      RunLipcart({"say", "hello", "--out", FreshDir("engine").string(), "--tts", "sam"});
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.stderr_text.find("sam not in {espeak,festival}"), std::string::npos)
      << out.stderr_text;
}

TEST(SayCli, RejectsAnOutputDirectoryThatCannotBeCreated) {
  const fs::path file = FreshDir("unwritable") / "a-file";
  std::ofstream(file) << "x";
  const auto out = RunLipcart({"say", "hello", "--out", (file / "sub").string()});
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_NE(out.stderr_text.find("cannot create the directory"), std::string::npos)
      << out.stderr_text;
  EXPECT_NE(out.stderr_text.find("a-file/sub"), std::string::npos) << out.stderr_text;
}

TEST(SayCli, ReportsAMissingFestivalBinaryGivenByPath) {
  const auto out = RunLipcart({"say", "hello", "--out", FreshDir("fest1").string(), "--tts",
                               "festival", "--festival", "/nonexistent/festival"});
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.stderr_text.find("cannot run '/nonexistent/festival'"), std::string::npos)
      << out.stderr_text;
}

TEST(SayCli, ReportsAFestivalMissingFromPath) {
  const auto out =
      RunLipcart({"say", "hello", "--out", FreshDir("fest2").string(), "--tts", "festival"},
                 "/nonexistent-bin");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.stderr_text.find("cannot run 'festival' (looked up on PATH)"), std::string::npos)
      << out.stderr_text;
}

TEST(SayCli, ReportsAFailingFfmpegWithItsStderr) {
  const fs::path dir = FreshDir("ffmpeg-fails");
  const fs::path fake = dir / "fake-ffmpeg";
  std::ofstream(fake) << "#!/bin/sh\necho 'first line' >&2\necho 'codec exploded' >&2\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  const auto out =
      RunLipcart({"say", "hello", "--out", (dir / "out").string(), "--ffmpeg", fake.string()});
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_NE(out.stderr_text.find("exited with status 3"), std::string::npos) << out.stderr_text;
  EXPECT_NE(out.stderr_text.find("codec exploded"), std::string::npos) << out.stderr_text;
}

TEST(SayCli, ReportsAMissingFfmpeg) {
  const auto out = RunLipcart({"say", "hello", "--out", FreshDir("ffmpeg-missing").string()},
                              "/nonexistent-bin");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.stderr_text.find("cannot run 'ffmpeg'"), std::string::npos) << out.stderr_text;
}

TEST(SayCli, ReportsAnUnknownEspeakVoice) {
  const auto out =
      RunLipcart({"say", "hello", "--out", FreshDir("voice").string(), "--voice", "xx-nonesuch"});
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.stderr_text.find("unknown voice 'xx-nonesuch'"), std::string::npos)
      << out.stderr_text;
}

}  // namespace
}  // namespace lipcart::tts::testing
