// The model file: exact round trips, and rejection (never a crash) of truncated, corrupt,
// hostile and inconsistent bytes. The test re-implements the documented framing and checksum
// (docs/model-format.md) instead of using the library's, so it also checks the spec.
#include "lipcart/model_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace lipcart {
namespace {

namespace fs = std::filesystem;

// 4 markers, K = 3, the English phone set and default questions, a 3-node tree for "aa" and a
// 1-node back-off tree for every other phone; every field off its default, and doubles whose
// bit patterns are easy to lose (-0.0, a denormal, the largest double).
Model TinyModel() {
  Model m;
  m.name = std::string("tiny\0model \xc3\xa9", 13);
  m.version = "test-1";
  m.frame_rate = {30000, 1001};
  m.marker_names = {"UpperLipCenter", "LowerLipCenter", "LeftCorner", "RightCorner"};
  m.phones = DefaultEnglishPhoneSet();
  m.questions = DefaultQuestions(m.phones);
  m.klt.mean = Eigen::VectorXd::LinSpaced(12, -3.0, 3.0);
  m.klt.mean[0] = -0.0;
  m.klt.mean[1] = std::numeric_limits<double>::denorm_min();
  m.klt.basis.resize(12, 3);
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 3; ++c) m.klt.basis(r, c) = 0.01 * r + c + 1.0 / 3;
  }
  m.klt.basis(11, 2) = std::numeric_limits<double>::max();
  m.klt.variances = Eigen::Vector3d(9, 4, 1);
  m.klt.total_variance = 20.125;
  const PhoneId aa = *m.phones.Find("aa");
  Tree a;
  a.name = "aa";
  a.serves = {aa};
  a.nodes = {{0, 1, 2, 10, 2.5}, {-1, -1, -1, 4, 1.0 / 7}, {-1, -1, -1, 6, 0.0}};
  a.centroids.resize(3, 4);
  a.centroids << 1, 2, 3, 0.5, 1.5, -1, 0.1, 0.25, 2, 2.25, -2, 1.0;
  Tree rest;
  rest.name = "~rest";
  rest.nodes = {{-1, -1, -1, 100, 3.0}};
  rest.centroids = Eigen::RowVector4d(0.1, 0.2, 0.3, 0.0);
  for (PhoneId p = 0; p < m.phones.size(); ++p) {
    if (p != aa) rest.serves.push_back(p);
    m.tree_for_phone.push_back(p == aa ? 0 : 1);
  }
  m.trees = {a, rest};
  TrainingOptions& o = m.training;
  o.dims = 3;
  o.klt_fraction = 0.3;
  o.time_scale = 7.5;
  o.min_event_excursion_mm = 0.25;
  o.event_rule = EventRule::kNearestCentre;
  o.tree = {7, SplitCriterion::kSumOfMeans, 0.01, true, 9};
  o.upper_lip = "UL";
  o.lower_lip = "LL";
  o.vertical_axis = 2;
  o.frame_rate = {100, 1};
  m.summary = {11, 2222, 333, 300, 4, 444, 0xdeadbeefcafef00dULL, 12.5};
  return m;
}

uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

void ExpectSameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      EXPECT_EQ(Bits(a(r, c)), Bits(b(r, c))) << what << "(" << r << ", " << c << ")";
    }
  }
}

void ExpectSameModel(const Model& a, const Model& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.frame_rate, b.frame_rate);
  EXPECT_EQ(a.marker_names, b.marker_names);
  ASSERT_EQ(a.phones.size(), b.phones.size());
  EXPECT_EQ(a.phones.silence(), b.phones.silence());
  for (PhoneId p = 0; p < a.phones.size(); ++p) {
    const PhoneFeatures& x = a.phones.phone(p).features;
    const PhoneFeatures& y = b.phones.phone(p).features;
    EXPECT_EQ(a.phones.name(p), b.phones.name(p));
    EXPECT_TRUE(x.kind == y.kind && x.height == y.height && x.backness == y.backness &&
                x.rounded == y.rounded && x.diphthong == y.diphthong && x.rhotic == y.rhotic &&
                x.place == y.place && x.manner == y.manner && x.voiced == y.voiced &&
                x.syllabic == y.syllabic)
        << "features of phone " << p;
  }
  ASSERT_EQ(a.questions.size(), b.questions.size());
  for (size_t i = 0; i < a.questions.size(); ++i) {
    EXPECT_EQ(a.questions[i].name, b.questions[i].name);
    EXPECT_EQ(a.questions[i].side, b.questions[i].side);
    EXPECT_EQ(a.questions[i].members, b.questions[i].members) << "question " << i;
  }
  ExpectSameMatrix(a.klt.mean, b.klt.mean, "mean");
  ExpectSameMatrix(a.klt.basis, b.klt.basis, "basis");
  ExpectSameMatrix(a.klt.variances, b.klt.variances, "variances");
  EXPECT_EQ(Bits(a.klt.total_variance), Bits(b.klt.total_variance));
  ASSERT_EQ(a.trees.size(), b.trees.size());
  for (size_t t = 0; t < a.trees.size(); ++t) {
    const Tree& x = a.trees[t];
    const Tree& y = b.trees[t];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.serves, y.serves);
    ASSERT_EQ(x.nodes.size(), y.nodes.size());
    for (size_t n = 0; n < x.nodes.size(); ++n) {
      EXPECT_EQ(x.nodes[n].question, y.nodes[n].question);
      EXPECT_EQ(x.nodes[n].yes, y.nodes[n].yes);
      EXPECT_EQ(x.nodes[n].no, y.nodes[n].no);
      EXPECT_EQ(x.nodes[n].count, y.nodes[n].count);
      EXPECT_EQ(Bits(x.nodes[n].impurity), Bits(y.nodes[n].impurity));
    }
    ExpectSameMatrix(x.centroids, y.centroids, "centroids of tree " + std::to_string(t));
  }
  EXPECT_EQ(a.tree_for_phone, b.tree_for_phone);
  const TrainingOptions& o = a.training;
  const TrainingOptions& p = b.training;
  EXPECT_EQ(o.dims, p.dims);
  EXPECT_EQ(Bits(o.klt_fraction), Bits(p.klt_fraction));
  EXPECT_EQ(Bits(o.time_scale), Bits(p.time_scale));
  EXPECT_EQ(Bits(o.min_event_excursion_mm), Bits(p.min_event_excursion_mm));
  EXPECT_EQ(o.event_rule, p.event_rule);
  EXPECT_EQ(o.tree.min_leaf, p.tree.min_leaf);
  EXPECT_EQ(o.tree.criterion, p.tree.criterion);
  EXPECT_EQ(Bits(o.tree.min_relative_gain), Bits(p.tree.min_relative_gain));
  EXPECT_EQ(o.tree.remove_used_questions, p.tree.remove_used_questions);
  EXPECT_EQ(o.tree.max_depth, p.tree.max_depth);
  EXPECT_EQ(o.upper_lip, p.upper_lip);
  EXPECT_EQ(o.lower_lip, p.lower_lip);
  EXPECT_EQ(o.vertical_axis, p.vertical_axis);
  EXPECT_EQ(o.frame_rate, p.frame_rate);
  const TrainingSummary& s = a.summary;
  const TrainingSummary& u = b.summary;
  EXPECT_EQ(s.utterances, u.utterances);
  EXPECT_EQ(s.frames, u.frames);
  EXPECT_EQ(s.phones, u.phones);
  EXPECT_EQ(s.phones_with_event, u.phones_with_event);
  EXPECT_EQ(s.klt_utterances, u.klt_utterances);
  EXPECT_EQ(s.klt_frames, u.klt_frames);
  EXPECT_EQ(s.corpus_hash, u.corpus_hash);
  EXPECT_EQ(Bits(s.seconds), Bits(u.seconds));
}

// ---- the documented framing, independently of the library ----

std::string Le32(uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>(v >> (8 * i));
  return s;
}
std::string Le64(uint64_t v) {
  std::string s(8, '\0');
  for (int i = 0; i < 8; ++i) s[i] = static_cast<char>(v >> (8 * i));
  return s;
}
uint64_t Get64(std::string_view b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b[at + i]);
  return v;
}
uint64_t Fnv1a(std::string_view b) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : b) h = (h ^ static_cast<uint8_t>(c)) * 0x100000001b3ULL;
  return h;
}

struct Section {
  std::string tag;
  std::string payload;
};

std::vector<Section> SplitSections(const std::string& file) {
  std::vector<Section> out;
  size_t at = 12;
  while (file.compare(at, 4, "END ") != 0) {
    const uint64_t len = Get64(file, at + 4);
    out.push_back({file.substr(at, 4), file.substr(at + 12, len)});
    at += 12 + len;
  }
  return out;
}

std::string Assemble(const std::vector<Section>& sections, uint32_t version = 1) {
  std::string f = std::string(kModelMagic, 8) + Le32(version);
  for (const Section& s : sections) f += s.tag + Le64(s.payload.size()) + s.payload;
  f += "END " + Le64(8);
  return f + Le64(Fnv1a(f));
}

std::string Reseal(std::string file) {
  const size_t body = file.size() - 8;
  return file.replace(body, 8, Le64(Fnv1a(std::string_view(file).substr(0, body))));
}

std::string& Payload(std::vector<Section>& sections, const std::string& tag) {
  for (Section& s : sections) {
    if (s.tag == tag) return s.payload;
  }
  ADD_FAILURE() << "no section " << tag;
  return sections[0].payload;
}

// `bytes` are rejected with `code` and a message containing `needle`.
::testing::AssertionResult Rejects(std::string_view bytes, StatusCode code,
                                   std::string_view needle) {
  const Result<Model> r = ParseModel(bytes, "m.lcm");
  if (r.ok()) return ::testing::AssertionFailure() << "accepted";
  const Status s = r.status();
  if (s.code() != code || s.message().find(needle) == std::string::npos) {
    return ::testing::AssertionFailure()
           << s.ToString() << "\n  expected " << StatusCodeName(code) << " containing: " << needle;
  }
  return ::testing::AssertionSuccess();
}

std::string Patch32(std::string s, size_t at, uint32_t v) { return s.replace(at, 4, Le32(v)); }

// ---- round trips ----

TEST(ModelFile, SurvivesRoundTripExactly) {
  const Model m = TinyModel();
  ASSERT_TRUE(m.Validate().ok()) << m.Validate().ToString();
  const Result<Model> back = ParseModel(SerializeModel(m), "m.lcm");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameModel(m, *back);
}

TEST(ModelFile, ReserialisesToIdenticalBytes) {
  const std::string bytes = SerializeModel(TinyModel());
  EXPECT_EQ(SerializeModel(TinyModel()), bytes);
  const Result<Model> back = ParseModel(bytes, "m.lcm");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(SerializeModel(*back), bytes);
}

TEST(ModelFile, HasTheDocumentedLayout) {
  const std::string bytes = SerializeModel(TinyModel());
  EXPECT_EQ(bytes.substr(0, 8), std::string("LIPCART\x1a", 8));
  EXPECT_EQ(bytes.substr(8, 4), Le32(1));
  std::vector<std::string> tags;
  for (const Section& s : SplitSections(bytes)) tags.push_back(s.tag);
  EXPECT_EQ(tags, (std::vector<std::string>{"INFO", "RATE", "MARK", "PHON", "QUES", "KLT ", "TREE",
                                            "TMAP", "TOPT", "SUMM"}));
  std::vector<Section> sections = SplitSections(bytes);
  EXPECT_EQ(Assemble(sections), bytes);  // END trailer and FNV-1a as documented
  EXPECT_EQ(Payload(sections, "RATE"), Le64(30000) + Le64(1001));
  EXPECT_EQ(Payload(sections, "INFO").substr(0, 4), Le32(13));
  // KLT: u32 D, u32 K, u32 12 + mean, u32 36 + basis column-major: basis(0,0), basis(1,0)...
  const Model m = TinyModel();
  const std::string& klt = Payload(sections, "KLT ");
  EXPECT_EQ(klt.substr(0, 12), Le32(12) + Le32(3) + Le32(12));
  EXPECT_EQ(klt.substr(108, 20),
            Le32(36) + Le64(Bits(m.klt.basis(0, 0))) + Le64(Bits(m.klt.basis(1, 0))));
  // TREE: tree 0 = u32 2 "aa", u32 1, serves, u32 3, 3 nodes of 24 bytes, u32 3, u32 4, then
  // the centroids row by row.
  const std::string& tree = Payload(sections, "TREE");
  EXPECT_EQ(tree.substr(18, 12), Le32(3) + Le32(0) + Le32(1));  // 3 nodes; node 0: q 0, yes 1
  EXPECT_EQ(tree.substr(94, 24), Le32(3) + Le32(4) + Le64(Bits(1.0)) + Le64(Bits(2.0)));
}

// ---- damage ----

TEST(ModelFile, RejectsEveryTruncation) {
  const std::string bytes = SerializeModel(TinyModel());
  for (size_t n = 0; n < bytes.size(); ++n) {
    const Result<Model> r = ParseModel(std::string_view(bytes).substr(0, n), "m.lcm");
    ASSERT_FALSE(r.ok()) << "accepted a prefix of " << n << " bytes";
    ASSERT_EQ(r.status().code(), StatusCode::kDataLoss) << n << ": " << r.status().ToString();
  }
  const size_t tree_at = bytes.find("TREE");
  EXPECT_TRUE(Rejects(bytes.substr(0, tree_at + 40), StatusCode::kDataLoss,
                      "m.lcm: truncated in section TREE: payload needs "));
  EXPECT_TRUE(Rejects(bytes.substr(0, tree_at), StatusCode::kDataLoss,
                      "m.lcm: truncated after section KLT: no END trailer"));
}

TEST(ModelFile, DetectsEveryFlippedByte) {
  const std::string bytes = SerializeModel(TinyModel());
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (const uint8_t mask : {0x01, 0x80, 0xff}) {
      std::string bad = bytes;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      const Result<Model> r = ParseModel(bad, "m.lcm");
      ASSERT_FALSE(r.ok()) << "accepted a flip of byte " << i << " by " << int{mask};
      // Only the version field can read as "newer than supported" rather than corrupt.
      const bool version = i >= 8 && i < 12;
      ASSERT_TRUE(r.status().code() == StatusCode::kDataLoss ||
                  (version && r.status().code() == StatusCode::kInvalidArgument))
          << i << ": " << r.status().ToString();
    }
  }
  std::string bad = bytes;
  bad[bytes.size() / 2] ^= 0x10;
  const Result<Model> r = ParseModel(bad, "m.lcm");
  EXPECT_EQ(r.status().message(), "m.lcm: checksum mismatch (file is corrupt)");
}

TEST(ModelFile, NeverCrashesOnFlippedBytesWithAValidChecksum) {
  const std::string bytes = SerializeModel(TinyModel());
  int accepted = 0;
  for (size_t i = 12; i + 8 < bytes.size(); ++i) {
    for (const uint8_t mask : {0x01, 0xff}) {
      std::string bad = bytes;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      bad = Reseal(bad);
      const Result<Model> r = ParseModel(bad, "m.lcm");
      if (!r.ok()) continue;
      ++accepted;
      // The encoding is canonical: anything accepted re-serialises to the same bytes.
      ASSERT_EQ(SerializeModel(*r), bad) << "byte " << i;
    }
  }
  EXPECT_GT(accepted, 0);  // e.g. a changed double or name is still a valid model
}

TEST(ModelFile, NeverCrashesOnRandomDamageWithAValidChecksum) {
  const std::string bytes = SerializeModel(TinyModel());
  std::mt19937 rng(20240607);
  for (int iter = 0; iter < 3000; ++iter) {
    std::string bad = bytes;
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits; ++e) {
      const size_t at = 12 + rng() % (bad.size() - 20);
      switch (rng() % 3) {
        case 0:
          bad[at] = static_cast<char>(rng());
          break;
        case 1:
          bad.erase(at, 1 + rng() % 16);
          break;
        default:
          bad.insert(at, std::string(1 + rng() % 16, static_cast<char>(rng())));
          break;
      }
    }
    const Result<Model> r = ParseModel(Reseal(bad), "m.lcm");
    if (r.ok()) {
      EXPECT_TRUE(r->Validate().ok());
    }
  }
}

TEST(ModelFile, RejectsWrongMagic) {
  std::string bytes = SerializeModel(TinyModel());
  bytes[3] = 'X';
  EXPECT_TRUE(Rejects(bytes, StatusCode::kDataLoss, "m.lcm: not a lipcart model (bad magic)"));
  EXPECT_TRUE(Rejects("PathFileType\t4\t(X/Y/Z)", StatusCode::kDataLoss, "bad magic"));
  EXPECT_TRUE(Rejects("LIP", StatusCode::kDataLoss, "m.lcm: truncated in the header"));
}

TEST(ModelFile, RejectsANewerFormatVersion) {
  const std::string bytes = Patch32(SerializeModel(TinyModel()), 8, 7);
  EXPECT_TRUE(Rejects(bytes, StatusCode::kInvalidArgument,
                      "m.lcm: format version 7 is newer than this build supports (1)"));
  EXPECT_TRUE(Rejects(Patch32(bytes, 8, 0), StatusCode::kDataLoss, "format version 0"));
}

TEST(ModelFile, SkipsUnknownSections) {
  const Model m = TinyModel();
  std::vector<Section> sections = SplitSections(SerializeModel(m));
  sections.insert(sections.begin() + 3, {"XTRA", "written by a newer lipcart"});
  sections.push_back({"\x01\x02\x03\x04", ""});
  const Result<Model> back = ParseModel(Assemble(sections), "m.lcm");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameModel(m, *back);
}

TEST(ModelFile, AcceptsSectionsInAnyOrder) {
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  std::reverse(sections.begin(), sections.end());
  const Result<Model> back = ParseModel(Assemble(sections), "m.lcm");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameModel(TinyModel(), *back);
}

TEST(ModelFile, RejectsAMissingRequiredSection) {
  const std::vector<Section> all = SplitSections(SerializeModel(TinyModel()));
  for (size_t i = 0; i < all.size(); ++i) {
    std::vector<Section> sections = all;
    sections.erase(sections.begin() + static_cast<long>(i));
    std::string name = all[i].tag;
    while (name.back() == ' ') name.pop_back();
    EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                        "m.lcm: missing required section " + name));
  }
}

TEST(ModelFile, RejectsADuplicatedSection) {
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  sections.push_back(sections[1]);
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                      "m.lcm: section RATE appears twice"));
}

TEST(ModelFile, RejectsBytesAfterTheTrailer) {
  EXPECT_TRUE(Rejects(SerializeModel(TinyModel()) + "x", StatusCode::kDataLoss, "END"));
  // An END section before the last one ends the file early, even with a valid checksum.
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  sections.insert(sections.begin() + 2, {"END ", Le64(0)});
  EXPECT_TRUE(
      Rejects(Assemble(sections), StatusCode::kDataLoss, "unexpected bytes after the END trailer"));
}

TEST(ModelFile, RejectsUnreadBytesAtTheEndOfASection) {
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  Payload(sections, "INFO") += "?";
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                      "m.lcm: section INFO: 1 unexpected bytes after the last field"));
}

TEST(ModelFile, RejectsASectionShorterThanItsContents) {
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  std::string& tree = Payload(sections, "TREE");
  tree.resize(tree.size() - 10);
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kDataLoss,
                      "m.lcm: truncated in section TREE (tree 1 '~rest'): centroids needs 32 "
                      "bytes at offset "));
}

// ---- consistent checksum, inconsistent content ----

TEST(ModelFile, NamesTheFieldOfAnInconsistentModel) {
  Model m = TinyModel();
  m.trees[0].nodes[0].yes = 7;
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: tree 0 'aa' node 0: yes child 7"));
  m = TinyModel();
  m.klt.basis(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: KLT: basis(2, 1) is not finite"));
  m = TinyModel();
  m.klt.variances = Eigen::Vector2d(1, 2);
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: section KLT: variances has 2 values, expected 3 (K = 3)"));
  m = TinyModel();
  m.klt.mean.resize(11);
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: section KLT: mean has 11 values, expected 12 (D = 12)"));
  m = TinyModel();
  m.tree_for_phone[5] = 2;
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument, "m.lcm: tree_for_phone[5]"));
  m = TinyModel();
  m.trees[0].centroids(0, 3) = 2.0;
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: tree 0 'aa' node 0: relative time 2"));
  m = TinyModel();
  m.questions[4].members.push_back(1);
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument, "m.lcm: question 4"));
}

TEST(ModelFile, RejectsEnumAndBoolBytesOutOfRange) {
  // PHON payload: u32 count, then phone 0 = u32 3, "sil", kind, height, backness, rounded...
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  std::string& phon = Payload(sections, "PHON");
  ASSERT_EQ(phon.substr(4, 7), Le32(3) + "sil");
  const std::string good = phon;
  phon[11] = 9;
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                      "m.lcm: section PHON (phone 0 'sil'): kind 9 is out of range (0..2)"));
  phon = good;
  phon[14] = 2;
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                      "section PHON (phone 0 'sil'): rounded is 2, expected 0 or 1"));
  Model m = TinyModel();
  m.training.event_rule = static_cast<EventRule>(5);
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument,
                      "m.lcm: section TOPT: event_rule 5 is out of range (0..1)"));
  m = TinyModel();
  m.questions[0].side = static_cast<ContextSide>(3);
  EXPECT_TRUE(Rejects(SerializeModel(m), StatusCode::kInvalidArgument, "side 3"));
}

TEST(ModelFile, RejectsStrayBitsInAQuestionBitmap) {
  const int phones = DefaultEnglishPhoneSet().size();
  if (phones % 8 == 0) GTEST_SKIP() << "no padding bits with " << phones << " phones";
  std::vector<Section> sections = SplitSections(SerializeModel(TinyModel()));
  std::string& ques = Payload(sections, "QUES");
  const uint32_t name_len = static_cast<uint8_t>(ques[4]);
  const size_t last = 4 + 4 + name_len + 1 + 4 + static_cast<size_t>(phones + 7) / 8 - 1;
  ques[last] = static_cast<char>(ques[last] | 0x80);
  EXPECT_TRUE(Rejects(Assemble(sections), StatusCode::kInvalidArgument,
                      "(question 0 '" + DefaultQuestions(DefaultEnglishPhoneSet())[0].name +
                          "'): member bitmap has bits set past member"));
}

TEST(ModelFile, RejectsHugeCountsBeforeAllocating) {
  const std::vector<Section> all = SplitSections(SerializeModel(TinyModel()));
  auto with = [&](const std::string& tag, size_t at, uint32_t value) {
    std::vector<Section> sections = all;
    std::string& p = Payload(sections, tag);
    p = Patch32(p, at, value);
    return Assemble(sections);
  };
  EXPECT_TRUE(Rejects(with("TREE", 0, 0xffffffff), StatusCode::kInvalidArgument,
                      "m.lcm: section TREE: tree count 4294967295 exceeds the limit 100000"));
  // TREE: u32 trees, u32 2 "aa", u32 1 serves, i32 serves[0], u32 nodes ...
  EXPECT_TRUE(Rejects(with("TREE", 18, 9'999'999), StatusCode::kDataLoss,
                      "m.lcm: truncated in section TREE (tree 0 'aa'): node count 9999999 needs "
                      "239999976 bytes at offset"));
  EXPECT_TRUE(Rejects(with("TREE", 18, 10'000'001), StatusCode::kInvalidArgument,
                      "node count 10000001 exceeds the limit 10000000"));
  EXPECT_TRUE(Rejects(with("PHON", 0, 1000), StatusCode::kDataLoss, "phone count 1000 needs"));
  EXPECT_TRUE(Rejects(with("PHON", 0, 1001), StatusCode::kInvalidArgument,
                      "phone count 1001 exceeds the limit 1000"));
  EXPECT_TRUE(Rejects(with("MARK", 4, 0xfffffff0), StatusCode::kInvalidArgument,
                      "m.lcm: section MARK (marker 0): name is 4294967280 bytes long"));
  EXPECT_TRUE(Rejects(with("QUES", 0, 100'001), StatusCode::kInvalidArgument,
                      "question count 100001 exceeds the limit 100000"));
  // D = 30000 would need 30000 x (1 + K) doubles: refused before allocating them.
  EXPECT_TRUE(Rejects(with("KLT ", 0, 30'000), StatusCode::kDataLoss,
                      "section KLT: KLT mean and basis needs 960000 bytes"));
  EXPECT_TRUE(Rejects(with("KLT ", 4, 0x7fffffff), StatusCode::kInvalidArgument,
                      "section KLT: K 2147483647 exceeds the limit 30000"));
  // KLT: u32 D, u32 K, u32 12, 12 doubles, u32 basis count at 108.
  EXPECT_TRUE(Rejects(with("KLT ", 108, 35), StatusCode::kInvalidArgument,
                      "section KLT: basis has 35 values, expected 36 (D x K = 12 x 3)"));
}

// ---- files ----

class ModelFileOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lipcart_model_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ModelFileOnDisk, WritesAndReadsBackTheSameModel) {
  const fs::path path = dir_ / "m.lcm";
  ASSERT_TRUE(WriteModelFile(TinyModel(), path).ok());
  const Result<Model> back = ReadModelFile(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameModel(TinyModel(), *back);
}

TEST_F(ModelFileOnDisk, ReplacesAnExistingFileAndLeavesNoTemporaryFiles) {
  const fs::path path = dir_ / "m.lcm";
  std::ofstream(path) << "old contents";
  ASSERT_TRUE(WriteModelFile(TinyModel(), path).ok());
  EXPECT_TRUE(ReadModelFile(path).ok());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ModelFileOnDisk, RefusesToWriteAnInvalidModelAndKeepsTheOldFile) {
  const fs::path path = dir_ / "m.lcm";
  ASSERT_TRUE(WriteModelFile(TinyModel(), path).ok());
  Model bad = TinyModel();
  bad.trees[1].nodes[0].count = -4;
  const Status s = WriteModelFile(bad, path);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("cannot write " + path.string() + ": invalid model: tree 1 '~rest'"),
            std::string::npos)
      << s.message();
  EXPECT_TRUE(ReadModelFile(path).ok());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ModelFileOnDisk, ReportsAnIoErrorNamingAFileThatCannotBeOpened) {
  const fs::path path = dir_ / "missing.lcm";
  const Result<Model> r = ReadModelFile(path);
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_NE(r.status().message().find(path.string()), std::string::npos);
  const Result<Model> d = ReadModelFile(dir_);
  EXPECT_EQ(d.status().code(), StatusCode::kIoError);
  EXPECT_NE(d.status().message().find("is a directory"), std::string::npos);
}

TEST_F(ModelFileOnDisk, ReportsAnIoErrorNamingAPathThatCannotBeWritten) {
  const fs::path path = dir_ / "no" / "such" / "m.lcm";
  const Status s = WriteModelFile(TinyModel(), path);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message().rfind("cannot write " + path.string() + ": ", 0), 0u) << s.message();
  const Status d = WriteModelFile(TinyModel(), dir_);  // a directory is in the way
  EXPECT_EQ(d.code(), StatusCode::kIoError) << d.ToString();
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 0);
}

TEST_F(ModelFileOnDisk, NamesThePathInFormatErrors) {
  const fs::path path = dir_ / "m.lcm";
  std::ofstream(path) << "not a model";
  const Result<Model> r = ReadModelFile(path);
  EXPECT_EQ(r.status().message(), path.string() + ": not a lipcart model (bad magic)");
}

}  // namespace
}  // namespace lipcart
