// Regression trees that cluster one phone's targets by the phonetic context it occurs in.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "lipcart/phone_set.h"
#include "lipcart/questions.h"
#include "lipcart/status.h"

namespace lipcart {

struct TreeNode {
  int32_t question = -1;  // index into the model's QuestionSet; -1 for a leaf
  int32_t yes = -1;       // child index when the question answers yes
  int32_t no = -1;        // child index otherwise
  int32_t count = 0;      // training targets that reached this node
  double impurity = 0;    // mean distance of those targets to their centroid (scaled space)

  bool is_leaf() const { return question < 0; }
};

// A tree over the targets of the phones it `serves`. Node 0 is the root. Every node keeps
// the centroid of its targets, so a tree can be cut at any depth (the root alone is the
// context-free per-phone mean).
struct Tree {
  std::string name;             // the phone name, or a back-off class such as "~Bilabial"
  std::vector<PhoneId> serves;  // phones whose targets were pooled to train it
  std::vector<TreeNode> nodes;
  // nodes x (K + 1): K KLT coefficients, then relative time in [0, 1] (unscaled).
  Eigen::MatrixXd centroids;

  // Index of the node reached for this context, stopping at `max_depth` (0 = root).
  int Walk(const QuestionSet& questions, PhoneId left, PhoneId right,
           int max_depth = 1 << 30) const;
  int Depth() const;
  int NumLeaves() const;
};

enum class SplitCriterion : uint8_t {
  // The paper read literally: impurity(yes) + impurity(no) < impurity(parent), each being a
  // mean distance. Splits rarely.
  kSumOfMeans = 0,
  // Count-weighted: (n_yes impurity(yes) + n_no impurity(no)) / n < impurity(parent), i.e.
  // the total distance to the centroids falls. Grows deep trees as in the paper's figures.
  kWeighted = 1,
};
inline constexpr SplitCriterion kMaxSplitCriterion = SplitCriterion::kWeighted;

struct TreeOptions {
  int min_leaf = 5;  // no child may have fewer targets
  SplitCriterion criterion = SplitCriterion::kWeighted;
  // A split must lower the impurity by at least this fraction of the parent's; 0 is the
  // bare "smaller than the parent" rule. 0.01 gave lower held-out error with a third fewer
  // leaves on the reference speaker (docs/evaluation.md).
  double min_relative_gain = 0.01;
  bool remove_used_questions = false;  // never ask a question twice on a path
  int max_depth = 64;
};

// Training targets for one tree: rows of `targets` (N x (K+1), time column already scaled
// by the caller) with each row's left and right neighbour.
struct TreeTrainingData {
  Eigen::MatrixXd targets;
  std::vector<PhoneId> left;
  std::vector<PhoneId> right;
};

// Grows a tree. `time_scale` is the factor that was applied to the time column, so the
// stored centroids can be unscaled. Fails if there are fewer than min_leaf targets.
Result<Tree> GrowTree(const TreeTrainingData& data, const QuestionSet& questions,
                      const TreeOptions& options, double time_scale);

// Mean Euclidean distance of the rows to their centroid.
double MeanDistanceToCentroid(const Eigen::MatrixXd& rows);

// Graphviz of a tree, like the paper's figures 3 and 4.
std::string TreeToDot(const Tree& tree, const QuestionSet& questions);
// Indented text form for `lipcart inspect`.
std::string TreeToText(const Tree& tree, const QuestionSet& questions);

}  // namespace lipcart
