#include "lipcart/tree.h"

#include <gtest/gtest.h>

#include <random>

namespace lipcart {
namespace {

// Three phones 0, 1, 2; questions: "R-is-1" (right == 1), "L-is-2" (left == 2), "R-is-0".
QuestionSet ThreeQuestions() {
  auto q = [](std::string name, ContextSide side, std::vector<uint8_t> m) {
    return Question{std::move(name), side, std::move(m)};
  };
  return {q("R-is-1", ContextSide::kRight, {0, 1, 0}), q("L-is-2", ContextSide::kLeft, {0, 0, 1}),
          q("R-is-0", ContextSide::kRight, {1, 0, 0})};
}

// Targets whose first coordinate is 10 when the left neighbour is phone 2, else 0, plus
// small noise; the right context is random and irrelevant.
TreeTrainingData PlantedLeftContext(int n, double noise, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, noise);
  std::uniform_int_distribution<int> phone(0, 2);
  TreeTrainingData d;
  d.targets.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const PhoneId left = phone(rng), right = phone(rng);
    d.left.push_back(left);
    d.right.push_back(right);
    d.targets(i, 0) = (left == 2 ? 10.0 : 0.0) + normal(rng);
    d.targets(i, 1) = normal(rng);
    d.targets(i, 2) = 0.5;  // relative time
  }
  return d;
}

TEST(GrowTree, SplitsOnThePlantedQuestion) {
  const auto questions = ThreeQuestions();
  auto tree = GrowTree(PlantedLeftContext(300, 0.5, 1), questions, TreeOptions{}, 1.0);
  ASSERT_TRUE(tree.ok()) << tree.status().ToString();
  ASSERT_FALSE(tree->nodes[0].is_leaf());
  EXPECT_EQ(questions[static_cast<size_t>(tree->nodes[0].question)].name, "L-is-2");
  const int yes = tree->nodes[0].yes;
  EXPECT_NEAR(tree->centroids(yes, 0), 10.0, 0.3);
  EXPECT_NEAR(tree->centroids(tree->nodes[0].no, 0), 0.0, 0.3);
  // Walking with left = 2 lands under the yes branch.
  const int leaf = tree->Walk(questions, 2, 0);
  EXPECT_NEAR(tree->centroids(leaf, 0), 10.0, 0.5);
}

TEST(GrowTree, SumOfMeansCriterionRefusesAUselessSplit) {
  // Pure noise: no question separates anything, so two child mean distances always sum to
  // about twice the parent's and the literal criterion never splits.
  TreeTrainingData d = PlantedLeftContext(400, 1.0, 2);
  d.targets.col(0).setZero();
  TreeOptions opt;
  opt.criterion = SplitCriterion::kSumOfMeans;
  opt.min_relative_gain = 0;
  auto tree = GrowTree(d, ThreeQuestions(), opt, 1.0);
  ASSERT_TRUE(tree.ok());
  EXPECT_EQ(tree->nodes.size(), 1u);
}

TEST(GrowTree, RefusesASplitThatDoesNotLowerTheImpurity) {
  // Identical targets: every split leaves the impurity at 0, which is not smaller.
  TreeTrainingData d = PlantedLeftContext(100, 0.0, 8);
  d.targets.col(0).setConstant(1.0);
  TreeOptions opt;
  opt.min_relative_gain = 0;
  auto tree = GrowTree(d, ThreeQuestions(), opt, 1.0);
  ASSERT_TRUE(tree.ok());
  EXPECT_EQ(tree->nodes.size(), 1u);
}

TEST(GrowTree, MinimumRelativeGainRefusesASplitThatBarelyHelps) {
  TreeTrainingData d = PlantedLeftContext(400, 1.0, 3);
  d.targets.col(0).setZero();
  TreeOptions opt;
  opt.min_relative_gain = 0.05;
  auto tree = GrowTree(d, ThreeQuestions(), opt, 1.0);
  ASSERT_TRUE(tree.ok());
  EXPECT_EQ(tree->nodes.size(), 1u);
  // The planted split gains far more than 5% and is still taken.
  auto planted = GrowTree(PlantedLeftContext(400, 0.5, 3), ThreeQuestions(), opt, 1.0);
  EXPECT_GT(planted->nodes.size(), 1u);
}

TEST(GrowTree, NoLeafHasFewerThanMinLeafMembers) {
  for (int min_leaf : {1, 5, 17}) {
    TreeOptions opt;
    opt.min_leaf = min_leaf;
    auto tree = GrowTree(PlantedLeftContext(200, 2.0, 4), ThreeQuestions(), opt, 1.0);
    ASSERT_TRUE(tree.ok());
    for (const auto& n : tree->nodes) EXPECT_GE(n.count, min_leaf);
    for (const auto& n : tree->nodes) {
      if (!n.is_leaf()) {
        EXPECT_EQ(tree->nodes[n.yes].count + tree->nodes[n.no].count, n.count);
      }
    }
  }
}

TEST(GrowTree, RemovingUsedQuestionsNeverRepeatsOneOnAPath) {
  TreeOptions opt;
  opt.remove_used_questions = true;
  opt.min_leaf = 1;
  auto tree = GrowTree(PlantedLeftContext(200, 2.0, 5), ThreeQuestions(), opt, 1.0);
  ASSERT_TRUE(tree.ok());
  // Each path has at most 3 internal nodes, all distinct.
  std::function<void(int, std::vector<int>)> check = [&](int node, std::vector<int> path) {
    const TreeNode& n = tree->nodes[node];
    if (n.is_leaf()) return;
    EXPECT_EQ(std::count(path.begin(), path.end(), n.question), 0);
    path.push_back(n.question);
    check(n.yes, path);
    check(n.no, path);
  };
  check(0, {});
  EXPECT_LE(tree->Depth(), 3);
}

TEST(GrowTree, StoresCentroidsWithTheTimeColumnUnscaled) {
  TreeTrainingData d = PlantedLeftContext(50, 0.1, 6);
  d.targets.col(2).setConstant(0.25 * 40.0);  // time 0.25 scaled by 40
  auto tree = GrowTree(d, ThreeQuestions(), TreeOptions{}, 40.0);
  ASSERT_TRUE(tree.ok());
  for (Eigen::Index n = 0; n < tree->centroids.rows(); ++n)
    EXPECT_NEAR(tree->centroids(n, 2), 0.25, 1e-12);
}

TEST(GrowTree, RejectsFewerTargetsThanMinLeaf) {
  auto tree = GrowTree(PlantedLeftContext(4, 0.1, 7), ThreeQuestions(), TreeOptions{}, 1.0);
  EXPECT_EQ(tree.status().code(), StatusCode::kInvalidArgument);
}

TEST(MeanDistanceToCentroid, IsTheAverageEuclideanDistance) {
  Eigen::MatrixXd rows(4, 2);
  rows << 1, 0, -1, 0, 0, 3, 0, -3;
  EXPECT_DOUBLE_EQ(MeanDistanceToCentroid(rows), 2.0);
}

TEST(TreeToDot, DrawsEveryNodeAndEdge) {
  const auto questions = ThreeQuestions();
  auto tree = GrowTree(PlantedLeftContext(300, 0.5, 1), questions, TreeOptions{}, 1.0);
  tree->name = "aa";
  const std::string dot = TreeToDot(*tree, questions);
  EXPECT_NE(dot.find("digraph \"aa\""), std::string::npos);
  EXPECT_NE(dot.find("L-is-2?"), std::string::npos);
  size_t edges = 0;
  for (size_t p = dot.find("->"); p != std::string::npos; p = dot.find("->", p + 1)) ++edges;
  EXPECT_EQ(edges, tree->nodes.size() - 1);
}

}  // namespace
}  // namespace lipcart
