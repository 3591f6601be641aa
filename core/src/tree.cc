#include "lipcart/tree.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "lipcart/model.h"

namespace lipcart {
namespace {

// Rows of `all` picked by `idx`, summed into `sum`.
void SumRows(const Eigen::MatrixXd& all, const std::vector<int>& idx, Eigen::VectorXd* sum) {
  sum->setZero(all.cols());
  for (int i : idx) *sum += all.row(i).transpose();
}

double MeanDistance(const Eigen::MatrixXd& all, const std::vector<int>& idx,
                    const Eigen::VectorXd& centroid) {
  if (idx.empty()) return 0;
  double total = 0;
  for (int i : idx) total += (all.row(i).transpose() - centroid).norm();
  return total / static_cast<double>(idx.size());
}

struct Split {
  int question = -1;
  double score = std::numeric_limits<double>::infinity();  // summed child impurity
};

class TreeGrower {
 public:
  TreeGrower(const TreeTrainingData& data, const QuestionSet& questions, const TreeOptions& options)
      : data_(data), questions_(questions), options_(options) {}

  Tree Grow(double time_scale) {
    std::vector<int> all(static_cast<size_t>(data_.targets.rows()));
    std::iota(all.begin(), all.end(), 0);
    std::vector<uint8_t> used(questions_.size(), 0);
    GrowNode(all, 0, &used);
    Tree tree;
    tree.nodes = std::move(nodes_);
    tree.centroids.resize(static_cast<Eigen::Index>(centroids_.size()), data_.targets.cols());
    for (size_t n = 0; n < centroids_.size(); ++n) {
      tree.centroids.row(static_cast<Eigen::Index>(n)) = centroids_[n].transpose();
    }
    if (time_scale > 0) tree.centroids.col(tree.centroids.cols() - 1) /= time_scale;
    return tree;
  }

 private:
  PhoneId Context(int i, ContextSide side) const {
    return side == ContextSide::kLeft ? data_.left[static_cast<size_t>(i)]
                                      : data_.right[static_cast<size_t>(i)];
  }

  int GrowNode(const std::vector<int>& idx, int depth, std::vector<uint8_t>* used) {
    const int id = static_cast<int>(nodes_.size());
    Eigen::VectorXd sum;
    SumRows(data_.targets, idx, &sum);
    Eigen::VectorXd centroid = sum / static_cast<double>(idx.size());
    TreeNode node;
    node.count = static_cast<int32_t>(idx.size());
    node.impurity = MeanDistance(data_.targets, idx, centroid);
    nodes_.push_back(node);
    centroids_.push_back(centroid);

    if (depth >= options_.max_depth || static_cast<int>(idx.size()) < 2 * options_.min_leaf) {
      return id;
    }
    const Split best = BestSplit(idx, sum, node.impurity, *used);
    if (best.question < 0) return id;

    std::vector<int> yes, no;
    Partition(idx, best.question, &yes, &no);
    if (options_.remove_used_questions) (*used)[static_cast<size_t>(best.question)] = 1;
    const int yes_id = GrowNode(yes, depth + 1, used);
    const int no_id = GrowNode(no, depth + 1, used);
    if (options_.remove_used_questions) (*used)[static_cast<size_t>(best.question)] = 0;
    nodes_[static_cast<size_t>(id)].question = best.question;
    nodes_[static_cast<size_t>(id)].yes = yes_id;
    nodes_[static_cast<size_t>(id)].no = no_id;
    return id;
  }

  void Partition(const std::vector<int>& idx, int q, std::vector<int>* yes,
                 std::vector<int>* no) const {
    const Question& question = questions_[static_cast<size_t>(q)];
    for (int i : idx) (question.Asks(Context(i, question.side)) ? yes : no)->push_back(i);
  }

  // Tries every question. Centroids come from per-context sums, so each question costs one
  // pass over the targets to measure the distances.
  Split BestSplit(const std::vector<int>& idx, const Eigen::VectorXd& total_sum,
                  double parent_impurity, const std::vector<uint8_t>& used) const {
    const Eigen::Index d = data_.targets.cols();
    int num_phones = 0;
    for (int i : idx) {
      num_phones = std::max({num_phones, data_.left[static_cast<size_t>(i)] + 1,
                             data_.right[static_cast<size_t>(i)] + 1});
    }
    for (const auto& q : questions_)
      num_phones = std::max(num_phones, static_cast<int>(q.members.size()));
    // Per side and context phone: count and sum of targets.
    std::vector<int> count[2] = {std::vector<int>(static_cast<size_t>(num_phones), 0),
                                 std::vector<int>(static_cast<size_t>(num_phones), 0)};
    Eigen::MatrixXd sums[2] = {Eigen::MatrixXd::Zero(d, num_phones),
                               Eigen::MatrixXd::Zero(d, num_phones)};
    for (int i : idx) {
      for (int s = 0; s < 2; ++s) {
        const PhoneId c = Context(i, static_cast<ContextSide>(s));
        ++count[s][static_cast<size_t>(c)];
        sums[s].col(c) += data_.targets.row(i).transpose();
      }
    }
    const double n = static_cast<double>(idx.size());
    Split best;
    Eigen::VectorXd yes_sum(d);
    for (size_t q = 0; q < questions_.size(); ++q) {
      if (used[q]) continue;
      const Question& question = questions_[q];
      const int s = static_cast<int>(question.side);
      int n_yes = 0;
      yes_sum.setZero();
      for (int p = 0; p < num_phones; ++p) {
        if (count[s][static_cast<size_t>(p)] == 0 || !question.Asks(p)) continue;
        n_yes += count[s][static_cast<size_t>(p)];
        yes_sum += sums[s].col(p);
      }
      const int n_no = static_cast<int>(idx.size()) - n_yes;
      if (n_yes < options_.min_leaf || n_no < options_.min_leaf) continue;
      const Eigen::VectorXd c_yes = yes_sum / n_yes;
      const Eigen::VectorXd c_no = (total_sum - yes_sum) / n_no;
      double d_yes = 0, d_no = 0;
      for (int i : idx) {
        const auto row = data_.targets.row(i).transpose();
        if (question.Asks(Context(i, question.side))) {
          d_yes += (row - c_yes).norm();
        } else {
          d_no += (row - c_no).norm();
        }
      }
      const double imp_yes = d_yes / n_yes, imp_no = d_no / n_no;
      const double score =
          options_.criterion == SplitCriterion::kSumOfMeans ? imp_yes + imp_no : (d_yes + d_no) / n;
      if (score < best.score) best = {static_cast<int>(q), score};
    }
    if (best.question < 0) return best;
    const double needed = parent_impurity * (1.0 - options_.min_relative_gain);
    if (!(best.score < needed)) best.question = -1;
    return best;
  }

  const TreeTrainingData& data_;
  const QuestionSet& questions_;
  const TreeOptions& options_;
  std::vector<TreeNode> nodes_;
  std::vector<Eigen::VectorXd> centroids_;
};

void AppendText(const Tree& tree, const QuestionSet& questions, int node, int indent,
                const std::string& prefix, std::string* out) {
  const TreeNode& n = tree.nodes[static_cast<size_t>(node)];
  out->append(static_cast<size_t>(indent) * 2, ' ');
  *out += prefix;
  if (n.is_leaf()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "leaf #%d n=%d impurity=%.3f t=%.2f\n", node, n.count,
                  n.impurity, tree.centroids(node, tree.centroids.cols() - 1));
    *out += buf;
    return;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, " n=%d impurity=%.3f\n", n.count, n.impurity);
  *out += questions[static_cast<size_t>(n.question)].name + "?" + buf;
  AppendText(tree, questions, n.yes, indent + 1, "yes: ", out);
  AppendText(tree, questions, n.no, indent + 1, "no:  ", out);
}

}  // namespace

int Tree::Walk(const QuestionSet& questions, PhoneId left, PhoneId right, int max_depth) const {
  int node = 0;
  for (int depth = 0; depth < max_depth; ++depth) {
    const TreeNode& n = nodes[static_cast<size_t>(node)];
    if (n.is_leaf()) break;
    const Question& q = questions[static_cast<size_t>(n.question)];
    node = q.Asks(q.side == ContextSide::kLeft ? left : right) ? n.yes : n.no;
  }
  return node;
}

int Tree::Depth() const {
  std::vector<int> depth(nodes.size(), 0);
  int deepest = 0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    deepest = std::max(deepest, depth[i]);
    if (!nodes[i].is_leaf()) {
      depth[static_cast<size_t>(nodes[i].yes)] = depth[i] + 1;
      depth[static_cast<size_t>(nodes[i].no)] = depth[i] + 1;
    }
  }
  return deepest;
}

int Tree::NumLeaves() const {
  return static_cast<int>(
      std::count_if(nodes.begin(), nodes.end(), [](const TreeNode& n) { return n.is_leaf(); }));
}

double MeanDistanceToCentroid(const Eigen::MatrixXd& rows) {
  if (rows.rows() == 0) return 0;
  const Eigen::RowVectorXd c = rows.colwise().mean();
  return (rows.rowwise() - c).rowwise().norm().mean();
}

Result<Tree> GrowTree(const TreeTrainingData& data, const QuestionSet& questions,
                      const TreeOptions& options, double time_scale) {
  const auto n = data.targets.rows();
  if (options.min_leaf < 1) return InvalidArgumentError("min_leaf must be at least 1");
  if (n < options.min_leaf) {
    return InvalidArgumentError(
        "a tree needs at least min_leaf=" + std::to_string(options.min_leaf) + " targets, got " +
        std::to_string(n));
  }
  if (static_cast<size_t>(n) != data.left.size() || static_cast<size_t>(n) != data.right.size()) {
    return InternalError("tree training data: context vectors disagree with target rows");
  }
  return TreeGrower(data, questions, options).Grow(time_scale);
}

std::string TreeToText(const Tree& tree, const QuestionSet& questions) {
  std::string out = "tree " + tree.name + ": " + std::to_string(tree.nodes.size()) + " nodes, " +
                    std::to_string(tree.NumLeaves()) + " leaves, depth " +
                    std::to_string(tree.Depth()) + "\n";
  AppendText(tree, questions, 0, 1, "", &out);
  return out;
}

std::string TreeToDot(const Tree& tree, const QuestionSet& questions) {
  std::string out = "digraph \"" + tree.name + "\" {\n  node [fontname=\"Helvetica\"];\n";
  for (size_t i = 0; i < tree.nodes.size(); ++i) {
    const TreeNode& n = tree.nodes[i];
    char label[160];
    if (n.is_leaf()) {
      std::snprintf(label, sizeof label, "target #%zu\\nn=%d t=%.2f", i, n.count,
                    tree.centroids(static_cast<Eigen::Index>(i), tree.centroids.cols() - 1));
      out += "  n" + std::to_string(i) + " [shape=box,label=\"" + label + "\"];\n";
    } else {
      std::snprintf(label, sizeof label, "%s?\\nn=%d",
                    questions[static_cast<size_t>(n.question)].name.c_str(), n.count);
      out += "  n" + std::to_string(i) + " [shape=ellipse,label=\"" + label + "\"];\n";
      out += "  n" + std::to_string(i) + " -> n" + std::to_string(n.yes) + " [label=\"yes\"];\n";
      out += "  n" + std::to_string(i) + " -> n" + std::to_string(n.no) + " [label=\"no\"];\n";
    }
  }
  out += "}\n";
  return out;
}

Eigen::VectorXd LookupTarget(const Model& model, PhoneId left, PhoneId phone, PhoneId right,
                             int max_depth) {
  const Tree& tree =
      model.trees[static_cast<size_t>(model.tree_for_phone[static_cast<size_t>(phone)])];
  return tree.centroids.row(tree.Walk(model.questions, left, right, max_depth)).transpose();
}

}  // namespace lipcart
