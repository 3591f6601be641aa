#include "test_models.h"

namespace lipcart::testing {

Model TinyModel() {
  Model m;
  m.name = "tiny";
  m.marker_names = {"A", "B", "C"};
  m.phones = DefaultEnglishPhoneSet();
  m.questions = DefaultQuestions(m.phones);
  m.klt.mean = Eigen::VectorXd::LinSpaced(9, 1, 9);
  m.klt.basis = Eigen::MatrixXd::Zero(9, 2);
  m.klt.basis(1, 0) = 1;  // marker A y
  m.klt.basis(4, 1) = 1;  // marker B y
  m.klt.variances = Eigen::Vector2d(4, 1);
  m.klt.total_variance = 6;
  const PhoneId t = *m.phones.Find("t");
  int rounded_q = -1;
  for (size_t i = 0; i < m.questions.size(); ++i) {
    if (m.questions[i].name == "R-Rounded") rounded_q = static_cast<int>(i);
  }
  for (PhoneId p = 0; p < m.phones.size(); ++p) {
    Tree tree;
    tree.name = m.phones.name(p);
    tree.serves = {p};
    if (p == t) {
      tree.nodes = {TreeNode{rounded_q, 1, 2, 10, 1.0}, TreeNode{-1, -1, -1, 5, 0.1},
                    TreeNode{-1, -1, -1, 5, 0.1}};
      tree.centroids.resize(3, 3);
      tree.centroids << 0, 0, 0.5, 30, 30, 0.3, -30, -30, 0.7;
    } else {
      tree.nodes = {TreeNode{-1, -1, -1, 5, 0.0}};
      tree.centroids.resize(1, 3);
      tree.centroids << p, -0.5 * p, 0.5;
    }
    m.trees.push_back(std::move(tree));
    m.tree_for_phone.push_back(p);
  }
  return m;
}

std::shared_ptr<const Synthesizer> TinySynthesizer() {
  return std::make_shared<const Synthesizer>(std::make_shared<const Model>(TinyModel()));
}

}  // namespace lipcart::testing
