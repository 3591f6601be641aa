// The committed Festival timings of the reference-speaker sentences
// (models/refspeaker/labels, made by tools/refspeaker/make-labels.sh) are what the default
// model is trained on, so they must stay readable, complete and long enough.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "lipcart/corpus.h"
#include "lipcart/labels.h"
#include "lipcart/phone_set.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;

const fs::path kRefSpeakerDir = fs::path(LIPCART_SOURCE_DIR) / "models/refspeaker";
constexpr Ticks kTicksPerSecond = 10'000'000;
constexpr Ticks kMinEdgeSilence = 1'500'000;  // 150 ms, the padding rule of make-labels.sh

std::vector<fs::path> LabelFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kRefSpeakerDir / "labels")) {
    if (entry.path().extension() == ".lab") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

int CountSentences() {
  std::ifstream in(kRefSpeakerDir / "sentences.txt");
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#' && line.find_first_not_of(" \t\r") != std::string::npos)
      ++n;
  }
  return n;
}

TEST(SentenceLabels, OneFilePerSentenceNamedByItsNumber) {
  ASSERT_TRUE(fs::is_directory(kRefSpeakerDir / "labels"));
  const std::vector<fs::path> files = LabelFiles();
  const int sentences = CountSentences();
  EXPECT_GE(files.size(), 300u);
  EXPECT_EQ(static_cast<int>(files.size()), sentences);
  for (size_t i = 0; i < files.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "s%04zu.lab", i + 1);
    EXPECT_EQ(files[i].filename().string(), name);
  }
}

TEST(SentenceLabels, ParseMapToTheDefaultPhonesAndLastOverHalfAnHour) {
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  Ticks total = 0;
  for (const fs::path& path : LabelFiles()) {
    SCOPED_TRACE(path.string());
    const auto labels = ReadHtkLabelFile(path);
    ASSERT_TRUE(labels.ok()) << labels.status().ToString();
    const auto timed = LabelsToPhones(*labels, phones, path.string());
    ASSERT_TRUE(timed.ok()) << timed.status().ToString();
    ASSERT_GE(timed->size(), 3u);
    EXPECT_EQ(timed->front().start, 0);
    // Silence at both ends, at least as long as the padding rule promises.
    EXPECT_EQ(timed->front().phone, phones.silence());
    EXPECT_EQ(timed->back().phone, phones.silence());
    EXPECT_GE(timed->front().end - timed->front().start, kMinEdgeSilence);
    EXPECT_GE(timed->back().end - timed->back().start, kMinEdgeSilence);
    // Adjacent silences are merged, so speech lies between any two.
    for (size_t i = 1; i < timed->size(); ++i) {
      EXPECT_FALSE((*timed)[i].phone == phones.silence() &&
                   (*timed)[i - 1].phone == phones.silence())
          << "two silences in a row at phone " << i;
    }
    total += timed->back().end;
  }
  EXPECT_GT(total, 30 * 60 * kTicksPerSecond)
      << "only " << static_cast<double>(total) / kTicksPerSecond << " s";
}

}  // namespace
}  // namespace lipcart
