#include "lipcart/corpus.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "lipcart/labels.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

namespace fs = std::filesystem;

// A fresh temporary directory per test, removed afterwards.
class CorpusDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lipcart_corpus_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // 1 s at 100 Hz of three markers; the lips open and close once.
  static MarkerTrack Track(std::vector<std::string> names = {"UpperLipCenter", "LowerLipCenter",
                                                             "Nose"}) {
    MarkerTrack t;
    t.marker_names = std::move(names);
    t.rate_hz = 100;
    t.positions.resize(101, static_cast<Eigen::Index>(3 * t.marker_names.size()));
    for (int f = 0; f <= 100; ++f) {
      for (Eigen::Index c = 0; c < t.positions.cols(); ++c) t.positions(f, c) = 0.01 * f * (c + 1);
    }
    return t;
  }
  void Write(const std::string& id, const MarkerTrack& t, const std::string& lab) {
    ASSERT_TRUE(WriteTrcFile(t, dir_ / (id + ".trc")).ok());
    if (!lab.empty()) {
      ASSERT_TRUE(WriteTextFile(dir_ / (id + ".lab"), lab).ok());
    }
  }
  Status Load() { return LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{}).status(); }
  void ExpectError(const std::string& fragment) {
    const Status st = Load();
    ASSERT_FALSE(st.ok()) << "expected an error containing: " << fragment;
    EXPECT_NE(st.message().find(fragment), std::string::npos)
        << st.message() << "\n  should contain: " << fragment;
  }

  fs::path dir_;
};

const char* kGoodLab =
    "0 2000000 sil\n2000000 5000000 B\n5000000 8000000 AA1\n8000000 10000000 pau\n";

TEST_F(CorpusDir, LoadsAndResamplesTo5994Hz) {
  Write("a", Track(), kGoodLab);
  auto corpus = LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{});
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  ASSERT_EQ(corpus->utterances.size(), 1u);
  const Utterance& u = corpus->utterances[0];
  EXPECT_EQ(u.track.num_frames(), 60);  // frames at n*1001/60000 s up to 1 s
  EXPECT_NEAR(u.track.rate_hz, 60000.0 / 1001.0, 1e-12);
  ASSERT_EQ(u.phones.size(), 4u);
  EXPECT_EQ(u.phones[2].phone, *DefaultEnglishPhoneSet().Find("aa"));
  EXPECT_EQ(u.phones[3].phone, DefaultEnglishPhoneSet().silence());
  EXPECT_EQ(corpus->upper_lip, 0);
  EXPECT_EQ(corpus->lower_lip, 1);
}

TEST_F(CorpusDir, AcceptsATextGridInPlaceOfTheLab) {
  Write("a", Track(), "");
  const char* grid =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = 1\n"
      "tiers? <exists>\nsize = 1\nitem []:\n    item [1]:\n        class = \"IntervalTier\"\n"
      "        name = \"phones\"\n        xmin = 0\n        xmax = 1\n"
      "        intervals: size = 2\n        intervals [1]:\n            xmin = 0\n"
      "            xmax = 0.4\n            text = \"sil\"\n        intervals [2]:\n"
      "            xmin = 0.4\n            xmax = 1\n            text = \"m\"\n";
  ASSERT_TRUE(WriteTextFile(dir_ / "a.TextGrid", grid).ok());
  auto corpus = LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{});
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  EXPECT_EQ(corpus->utterances[0].phones.size(), 2u);
}

TEST_F(CorpusDir, RejectsAnUnknownPhoneNamingFileAndLine) {
  Write("a", Track(), "0 5000000 sil\n5000000 10000000 qq\n");
  ExpectError("a.lab:2: unknown phone 'qq'");
}

TEST_F(CorpusDir, RejectsLabelsBeyondTheTrack) {
  Write("a", Track(), "0 5000000 sil\n5000000 12000000 aa\n");
  ExpectError("a.lab:2: label ends at 1.2000 s, beyond the track");
}

TEST_F(CorpusDir, RejectsUnsortedOverlappingAndGappedLabels) {
  Write("a", Track(), "0 5000000 sil\n4000000 10000000 aa\n");
  ExpectError("a.lab:2:");
  Write("a", Track(), "0 5000000 sil\n6000000 10000000 aa\n");
  ExpectError("a.lab:2:");
  Write("a", Track(), "5000000 10000000 sil\n0 5000000 aa\n");
  ExpectError("a.lab:2:");
}

TEST_F(CorpusDir, RejectsAnUtteranceWithAMissingMarker) {
  Write("a", Track(), kGoodLab);
  Write("b", Track({"UpperLipCenter", "LowerLipCenter", "Chin"}), kGoodLab);
  ExpectError("b.trc: marker 'Nose' is missing");
}

TEST_F(CorpusDir, RejectsMissingLipMarkersNamingTheFlag) {
  Write("a", Track({"UL", "LL", "Nose"}), kGoodLab);
  ExpectError("lip marker 'UpperLipCenter' (--upper-lip) is not in the corpus");
}

TEST_F(CorpusDir, RejectsATrackWithoutLabelsAndLabelsWithoutATrack) {
  Write("a", Track(), "");
  ExpectError("a.trc: track without labels");
  fs::remove(dir_ / "a.trc");
  ASSERT_TRUE(WriteTextFile(dir_ / "b.lab", kGoodLab).ok());
  ExpectError("b.lab: labels without a track");
}

TEST_F(CorpusDir, RejectsAnEmptyDirectoryAndAMissingOne) {
  ExpectError("has no .trc or .lab/.TextGrid files");
  EXPECT_EQ(LoadCorpus(dir_ / "nope", DefaultEnglishPhoneSet(), CorpusOptions{}).status().code(),
            StatusCode::kNotFound);
}

// A NaN sample is a missing one (filled, see gap_fill.h); a malformed number is an error.
TEST_F(CorpusDir, RejectsEmptyFilesAndMalformedSamplesButFillsANanSample) {
  Write("a", Track(), kGoodLab);
  ASSERT_TRUE(WriteTextFile(dir_ / "a.lab", "").ok());
  ExpectError("a.lab");
  Write("a", Track(), kGoodLab);
  const std::string good = FormatTrc(Track(), "a.trc");
  const size_t row = good.find("\n10\t");
  const size_t value = good.find('\t', good.find('\t', row + 1) + 1) + 1;
  for (const char* sample : {"nan", "1.2.3"}) {
    std::string trc = good;
    trc.replace(value, trc.find('\t', value) - value, sample);
    ASSERT_TRUE(WriteTextFile(dir_ / "a.trc", trc).ok());
    if (std::string(sample) == "nan") {
      auto c = LoadCorpus(dir_, DefaultEnglishPhoneSet(), CorpusOptions{});
      ASSERT_TRUE(c.ok()) << c.status().ToString();
      EXPECT_EQ(c->utterances[0].gaps.size(), 1u);
      EXPECT_TRUE(c->utterances[0].track.positions.allFinite());
    } else {
      ExpectError("a.trc:16: marker");
    }
  }
}

TEST_F(CorpusDir, RejectsWrongColumnCounts) {
  Write("a", Track(), kGoodLab);
  std::string trc = FormatTrc(Track(), "a.trc");
  trc += "102\t1.01\t1\t2\n";
  ASSERT_TRUE(WriteTextFile(dir_ / "a.trc", trc).ok());
  ExpectError("a.trc:");
  Write("a", Track(), "0 5000000\n");
  ExpectError("a.lab:1:");
}

TEST(LabelsToPhones, NormalisesStressAndSilenceAliases) {
  const std::vector<LabelSegment> labels = {
      {0, 10, "h#", 1}, {10, 20, "EY2", 2}, {20, 30, "sp", 3}};
  auto phones = LabelsToPhones(labels, DefaultEnglishPhoneSet(), "x");
  ASSERT_TRUE(phones.ok());
  EXPECT_EQ((*phones)[0].phone, DefaultEnglishPhoneSet().silence());
  EXPECT_EQ((*phones)[1].phone, *DefaultEnglishPhoneSet().Find("ey"));
  EXPECT_EQ((*phones)[2].phone, DefaultEnglishPhoneSet().silence());
}

}  // namespace
}  // namespace lipcart
