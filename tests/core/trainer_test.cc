#include "lipcart/trainer.h"

#include <gtest/gtest.h>

#include "lipcart/evaluation.h"
#include "lipcart/refspeaker/reference_speaker.h"

namespace lipcart {
namespace {

// A reference-speaker corpus of `n` utterances, in memory.
std::vector<Utterance> GeneratedUtterances(int n, uint64_t seed) {
  std::vector<Utterance> out;
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  for (int i = 0; i < n; ++i) {
    char id[16];
    std::snprintf(id, sizeof id, "u%04d", i);
    auto u = refspeaker::Speak(id, refspeaker::RandomPhoneSequence(8, seed + i), seed + i);
    EXPECT_TRUE(u.ok()) << u.status().ToString();
    auto timed = LabelsToPhones(u->labels, phones, id);
    out.push_back({u->id, std::move(u->track), std::move(timed).value()});
  }
  return out;
}

TEST(KltUtterances, PicksAnEvenlySpreadQuarter) {
  EXPECT_EQ(KltUtterances(8, 0.25), (std::vector<int>{3, 7}));
  EXPECT_EQ(KltUtterances(10, 0.25).size(), 2u);
  EXPECT_EQ(KltUtterances(3, 0.25), (std::vector<int>{0}));
  EXPECT_EQ(KltUtterances(4, 1.0).size(), 4u);
}

// The paper's claim made testable: on held-out utterances (id mod 5 == 0), the trees beat
// context-free per-phone targets (trees cut to the root), which beat the mean pose.
TEST(Train, TreeModelPredictsHeldOutUtterancesBetterThanPerPhoneMeansAndTheMeanPose) {
  auto all = GeneratedUtterances(150, 11);
  std::vector<Utterance> train, test;
  for (size_t i = 0; i < all.size(); ++i) (i % 5 == 0 ? test : train).push_back(std::move(all[i]));
  auto corpus = MakeCorpus(std::move(train), CorpusOptions{});
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  auto model = Train(*corpus, phones, DefaultQuestions(phones), TrainingOptions{});
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_GT(model->summary.phones_with_event, model->summary.phones / 2);
  EXPECT_GT(model->klt.VarianceExplained(), 0.9);

  auto synth = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  SynthesisOptions context_free;
  context_free.max_tree_depth = 0;
  ErrorSums tree, per_phone, mean_pose;
  for (const auto& u : test) {
    tree.Add(SynthesisError(synth, u).value());
    per_phone.Add(SynthesisError(synth, u, context_free).value());
    mean_pose.Add(MeanPoseError(*model, u));
  }
  RecordProperty("tree_rmse_mm", std::to_string(tree.Rmse()));
  RecordProperty("per_phone_rmse_mm", std::to_string(per_phone.Rmse()));
  RecordProperty("mean_pose_rmse_mm", std::to_string(mean_pose.Rmse()));
  std::printf("held-out RMSE: trees %.3f mm, per-phone means %.3f mm, mean pose %.3f mm\n",
              tree.Rmse(), per_phone.Rmse(), mean_pose.Rmse());
  EXPECT_LT(tree.Rmse(), per_phone.Rmse());
  EXPECT_LT(per_phone.Rmse(), mean_pose.Rmse());
}

TEST(Train, IsDeterministicAndRecordsTheCorpusHash) {
  auto a = MakeCorpus(GeneratedUtterances(20, 5), CorpusOptions{});
  auto b = MakeCorpus(GeneratedUtterances(20, 5), CorpusOptions{});
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  auto ma = Train(*a, phones, DefaultQuestions(phones), TrainingOptions{}, 1);
  auto mb = Train(*b, phones, DefaultQuestions(phones), TrainingOptions{}, 2);
  ASSERT_TRUE(ma.ok() && mb.ok());
  EXPECT_EQ(ma->summary.corpus_hash, mb->summary.corpus_hash);
  EXPECT_EQ(ma->summary.corpus_hash, a->Hash());
  ASSERT_EQ(ma->trees.size(), mb->trees.size());
  for (size_t t = 0; t < ma->trees.size(); ++t) {
    EXPECT_EQ(ma->trees[t].centroids, mb->trees[t].centroids) << ma->trees[t].name;
  }
}

TEST(Train, BacksOffPhonesWithTooFewExamplesToABroaderClass) {
  auto corpus = MakeCorpus(GeneratedUtterances(12, 9), CorpusOptions{});
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  auto model = Train(*corpus, phones, DefaultQuestions(phones), TrainingOptions{});
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  // Every phone, seen or not, maps to a tree; rare ones to a shared back-off tree.
  int shared = 0;
  for (PhoneId p = 0; p < phones.size(); ++p) {
    const Tree& t =
        model->trees[static_cast<size_t>(model->tree_for_phone[static_cast<size_t>(p)])];
    if (t.serves.size() > 1) {
      ++shared;
      EXPECT_EQ(t.name[0], '~');
    }
  }
  EXPECT_GT(shared, 0);
  // Synthesis of a never-seen phone works.
  auto synth = std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  EXPECT_TRUE(SynthesizeFrames(synth, {{*phones.Find("zh"), 0, 1000000}}).ok());
}

TEST(Train, RejectsBadOptions) {
  auto corpus = MakeCorpus(GeneratedUtterances(6, 3), CorpusOptions{});
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  TrainingOptions opt;
  opt.dims = 175;
  EXPECT_NE(
      Train(*corpus, phones, DefaultQuestions(phones), opt).status().message().find("--dims 175"),
      std::string::npos);
  opt = {};
  opt.klt_fraction = 0;
  EXPECT_FALSE(Train(*corpus, phones, DefaultQuestions(phones), opt).ok());
  opt = {};
  opt.tree.min_leaf = 100000;
  EXPECT_FALSE(Train(*corpus, phones, DefaultQuestions(phones), opt).ok());
}

}  // namespace
}  // namespace lipcart

namespace lipcart {
namespace {

TEST(Train, SparseSilenceBacksOffToATreeThatContainsSilence) {
  auto utts = GeneratedUtterances(12, 21);
  const PhoneSet& phones = DefaultEnglishPhoneSet();
  // Relabel every silence as "ah", so silence has no targets of its own.
  for (auto& u : utts) {
    for (auto& p : u.phones) {
      if (p.phone == phones.silence()) p.phone = *phones.Find("ah");
    }
  }
  auto corpus = MakeCorpus(std::move(utts), CorpusOptions{});
  auto model = Train(*corpus, phones, DefaultQuestions(phones), TrainingOptions{});
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const Tree& t = model->trees[static_cast<size_t>(
      model->tree_for_phone[static_cast<size_t>(phones.silence())])];
  EXPECT_EQ(t.name, "~All");
}

TEST(MakeCorpus, RejectsTracksAtAnotherRateOrWithWrongColumns) {
  auto utts = GeneratedUtterances(2, 4);
  utts[1].track.rate_hz = 100;
  EXPECT_NE(MakeCorpus(utts, CorpusOptions{}).status().message().find("not the corpus rate"),
            std::string::npos);
  utts = GeneratedUtterances(2, 4);
  utts[0].track.positions.conservativeResize(Eigen::NoChange, 10);
  EXPECT_NE(MakeCorpus(utts, CorpusOptions{}).status().message().find("columns for 58 markers"),
            std::string::npos);
}

}  // namespace
}  // namespace lipcart
