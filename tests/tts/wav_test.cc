#include "lipcart/tts/wav.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "lipcart/tts/subprocess.h"
#include "say_test_util.h"

namespace lipcart::tts {
namespace {

std::vector<int16_t> Ramp(int n) {
  std::vector<int16_t> s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<int16_t>((i * 977) % 65536 - 32768));
  return s;
}

TEST(WavFile, RoundTripsThroughTheWriterAndTheReader) {
  const auto samples = Ramp(1001);
  const auto path = testing::FreshDir("wav-rt") / "a.wav";
  ASSERT_TRUE(WriteWavFile(path, samples, 22050).ok());
  auto back = ReadWavFile(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->sample_rate_hz, 22050);
  EXPECT_EQ(back->samples, samples);
  EXPECT_EQ(std::filesystem::file_size(path), 44u + 2 * samples.size());
}

TEST(WavFile, WrittenFileIsReadByFfprobeAsMono16BitPcm) {
  const auto path = testing::FreshDir("wav-ffprobe") / "a.wav";
  ASSERT_TRUE(WriteWavFile(path, Ramp(16000), 16000).ok());
  auto probe = RunProcess(
      {"ffprobe", "-v", "error", "-show_entries", "stream=codec_name,sample_rate,channels,duration",
       "-of", "csv=p=0", path.string()},
      "", 30.0);
  ASSERT_TRUE(probe.ok()) << probe.status().ToString();
  EXPECT_EQ(probe->stdout_text, "pcm_s16le,16000,1,1.000000\n");
}

TEST(WavFile, ReaderReadsWhatFfmpegWritesIncludingItsListChunk) {
  const auto path = testing::FreshDir("wav-ffmpeg") / "sine.wav";
  auto made = RunProcess({"ffmpeg", "-v", "error", "-y", "-f", "lavfi", "-i",
                          "sine=frequency=440:sample_rate=8000:duration=0.5", "-ac", "1", "-c:a",
                          "pcm_s16le", path.string()},
                         "", 30.0);
  ASSERT_TRUE(made.ok() && made->exit_code == 0) << made->stderr_text;
  auto wav = ReadWavFile(path);
  ASSERT_TRUE(wav.ok()) << wav.status().ToString();
  EXPECT_EQ(wav->sample_rate_hz, 8000);
  EXPECT_EQ(wav->samples.size(), 4000u);
  // A 440 Hz sine: about 2 * 440 * 0.5 = 440 zero crossings.
  int crossings = 0;
  for (size_t i = 1; i < wav->samples.size(); ++i) {
    crossings += (wav->samples[i - 1] < 0) != (wav->samples[i] < 0);
  }
  EXPECT_NEAR(crossings, 440, 4);
}

TEST(WavFile, ReaderRejectsATruncatedDataChunk) {
  std::string bytes = FormatWav(Ramp(100), 16000);
  bytes.resize(bytes.size() - 11);
  auto r = ParseWav(bytes, "cut.wav");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("cut.wav: byte 44: truncated"), std::string::npos)
      << r.status().message();
}

TEST(WavFile, ReaderRejectsAFileCutInsideItsHeader) {
  const std::string bytes = FormatWav(Ramp(10), 16000);
  for (size_t n : {0, 5, 12, 20, 40}) {
    auto r = ParseWav(bytes.substr(0, n), "short.wav");
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << n << ": " << r.status().message();
  }
}

TEST(WavFile, ReaderRejectsNonWaveAndNonPcmInput) {
  EXPECT_NE(ParseWav(std::string_view("RIFF\x10\0\0\0AVI LIST", 16), "x.avi")
                .status()
                .message()
                .find("not a RIFF/WAVE"),
            std::string::npos);
  std::string float_wav = FormatWav(Ramp(4), 16000);
  float_wav[20] = 3;  // WAVE_FORMAT_IEEE_FLOAT
  EXPECT_NE(ParseWav(float_wav, "f.wav").status().message().find("not integer PCM"),
            std::string::npos);
  std::string eight_bit = FormatWav(Ramp(4), 16000);
  eight_bit[34] = 8;
  EXPECT_NE(ParseWav(eight_bit, "8.wav").status().message().find("8-bit samples"),
            std::string::npos);
  std::string odd = FormatWav(Ramp(4), 16000);
  odd[40] = 7;  // data size 7: not whole 2-byte frames
  EXPECT_NE(ParseWav(odd, "odd.wav").status().message().find("whole number"), std::string::npos);
}

TEST(WavFile, ReaderKeepsTheFirstChannelOfAStereoFile) {
  std::string s = FormatWav({1, -1, 2, -2, 3, -3}, 8000);
  s[22] = 2;  // channels
  s[32] = 4;  // block align
  auto r = ParseWav(s, "stereo.wav");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->samples, (std::vector<int16_t>{1, 2, 3}));
}

TEST(WavFile, ReaderNamesAMissingFile) {
  auto r = ReadWavFile("/nonexistent/dir/x.wav");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("/nonexistent/dir/x.wav"), std::string::npos);
}

}  // namespace
}  // namespace lipcart::tts
