// Model::Validate: one test per invariant the synthesizer and the model loader rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/model.h"
#include "lipcart/phone_set.h"
#include "lipcart/questions.h"

namespace lipcart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// 4 markers, K = 3, the English phone set and default questions, a 3-node tree for "aa" and
// a 1-node back-off tree for every other phone.
Model TinyModel() {
  Model m;
  m.marker_names = {"UpperLipCenter", "LowerLipCenter", "LeftCorner", "RightCorner"};
  m.phones = DefaultEnglishPhoneSet();
  m.questions = DefaultQuestions(m.phones);
  m.klt.mean = Eigen::VectorXd::LinSpaced(12, -3.0, 3.0);
  m.klt.basis = Eigen::MatrixXd::Identity(12, 3);
  m.klt.variances = Eigen::Vector3d(9, 4, 1);
  m.klt.total_variance = 20;
  const PhoneId aa = *m.phones.Find("aa");
  Tree a;
  a.name = "aa";
  a.serves = {aa};
  a.nodes = {{0, 1, 2, 10, 2.5}, {-1, -1, -1, 4, 1.0}, {-1, -1, -1, 6, 0.5}};
  a.centroids.resize(3, 4);
  a.centroids << 1, 2, 3, 0.5, 1, 1, 1, 0.25, 2, 2, 2, 0.75;
  Tree rest;
  rest.name = "~rest";
  rest.nodes = {{-1, -1, -1, 100, 3.0}};
  rest.centroids = Eigen::RowVector4d(0, 0, 0, 0.5);
  for (PhoneId p = 0; p < m.phones.size(); ++p) {
    if (p != aa) rest.serves.push_back(p);
    m.tree_for_phone.push_back(p == aa ? 0 : 1);
  }
  m.trees = {a, rest};
  return m;
}

// The model is rejected as InvalidArgument with a message containing `needle`.
::testing::AssertionResult RejectedWith(const Model& m, std::string_view needle) {
  const Status s = m.Validate();
  if (s.ok()) return ::testing::AssertionFailure() << "Validate() accepted the model";
  if (s.code() != StatusCode::kInvalidArgument || s.message().find(needle) == std::string::npos) {
    return ::testing::AssertionFailure() << s.ToString() << "\n  does not contain: " << needle;
  }
  return ::testing::AssertionSuccess();
}

std::vector<Phone> EnglishPhones() { return DefaultEnglishPhoneSet().phones(); }

TEST(ModelValidate, AcceptsAWellFormedModel) {
  const Status s = TinyModel().Validate();
  EXPECT_TRUE(s.ok()) << s.ToString();
}

TEST(ModelValidate, RejectsAnEmptyPhoneSet) {
  Model m = TinyModel();
  m.phones = PhoneSet();
  EXPECT_TRUE(RejectedWith(m, "phone set: phone set is empty"));
}

TEST(ModelValidate, RejectsAPhoneSetWithoutSilence) {
  Model m = TinyModel();
  std::vector<Phone> phones = EnglishPhones();
  phones[0].features.kind = PhoneKind::kConsonant;
  m.phones = PhoneSet(phones);  // PhoneSet does not check; Validate must
  EXPECT_TRUE(RejectedWith(m, "exactly one silence phone"));
}

TEST(ModelValidate, RejectsPhoneFeaturesOutOfRange) {
  std::vector<Phone> phones = EnglishPhones();
  phones[20].features.place = static_cast<Place>(42);
  Model m = TinyModel();
  m.phones = PhoneSet(phones);
  EXPECT_TRUE(RejectedWith(m, "phone 20 'b': place 42 is out of range (0..9)"));
  phones = EnglishPhones();
  phones[1].features.height = static_cast<VowelHeight>(4);
  m.phones = PhoneSet(phones);
  EXPECT_TRUE(RejectedWith(m, "phone 1 'aa': height 4"));
  phones = EnglishPhones();
  phones[2].features.manner = static_cast<Manner>(200);
  m.phones = PhoneSet(phones);
  EXPECT_TRUE(RejectedWith(m, "phone 2 'ae': manner 200"));
}

TEST(ModelValidate, RejectsAnInvalidFrameRate) {
  Model m = TinyModel();
  m.frame_rate = {0, 1001};
  EXPECT_TRUE(RejectedWith(m, "frame rate 0/1001 is not valid"));
  m.frame_rate = {60000, 2'000'000};
  EXPECT_TRUE(RejectedWith(m, "frame rate 60000/2000000"));
}

TEST(ModelValidate, RejectsAnEmptyMarkerName) {
  Model m = TinyModel();
  m.marker_names[2] = "";
  EXPECT_TRUE(RejectedWith(m, "marker 2 has an empty name"));
}

TEST(ModelValidate, RejectsDuplicateMarkerNames) {
  Model m = TinyModel();
  m.marker_names[3] = m.marker_names[1];
  EXPECT_TRUE(RejectedWith(m, "marker name 'LowerLipCenter' appears twice (markers 1 and 3)"));
}

TEST(ModelValidate, RejectsAQuestionWhoseBitmapIsNotPhoneSetSized) {
  Model m = TinyModel();
  m.questions[2].members.pop_back();
  EXPECT_TRUE(RejectedWith(m, "question 2 '" + m.questions[2].name + "': has " +
                                  std::to_string(m.phones.size() - 1) + " members"));
}

TEST(ModelValidate, RejectsAQuestionSideOutOfRange) {
  Model m = TinyModel();
  m.questions[1].side = static_cast<ContextSide>(2);
  EXPECT_TRUE(RejectedWith(m, "question 1 '" + m.questions[1].name + "': side 2 is out of range"));
}

TEST(ModelValidate, RejectsAQuestionMemberThatIsNotZeroOrOne) {
  Model m = TinyModel();
  m.questions[0].members[5] = 2;
  EXPECT_TRUE(RejectedWith(m, "member 5 is 2, expected 0 or 1"));
}

TEST(ModelValidate, RejectsKltInputDimsThatDoNotMatchTheMarkers) {
  Model m = TinyModel();
  m.marker_names.pop_back();
  EXPECT_TRUE(RejectedWith(m, "KLT: input dims 12 != 3 x 3 markers"));
}

TEST(ModelValidate, RejectsABasisWithTheWrongNumberOfRows) {
  Model m = TinyModel();
  m.klt.basis = Eigen::MatrixXd::Identity(11, 3);
  EXPECT_TRUE(RejectedWith(m, "KLT: basis has 11 rows, expected input dims 12"));
}

TEST(ModelValidate, RejectsZeroKltDims) {
  Model m = TinyModel();
  m.klt.basis.resize(12, 0);
  m.klt.variances.resize(0);
  EXPECT_TRUE(RejectedWith(m, "KLT: K = 0 is outside 1..12"));
}

TEST(ModelValidate, RejectsMoreKltDimsThanInputDims) {
  Model m = TinyModel();
  m.klt.basis = Eigen::MatrixXd::Zero(12, 13);
  m.klt.variances = Eigen::VectorXd::Ones(13);
  EXPECT_TRUE(RejectedWith(m, "KLT: K = 13 is outside 1..12"));
}

TEST(ModelValidate, RejectsVariancesOfTheWrongLength) {
  Model m = TinyModel();
  m.klt.variances = Eigen::Vector2d(9, 4);
  EXPECT_TRUE(RejectedWith(m, "KLT: variances has 2 values, expected K = 3"));
}

TEST(ModelValidate, RejectsNonFiniteKltNumbers) {
  Model m = TinyModel();
  m.klt.mean[4] = kNaN;
  EXPECT_TRUE(RejectedWith(m, "KLT: mean[4]"));
  m = TinyModel();
  m.klt.basis(7, 2) = kInf;
  EXPECT_TRUE(RejectedWith(m, "KLT: basis(7, 2) is not finite"));
  m = TinyModel();
  m.klt.variances[1] = kNaN;
  EXPECT_TRUE(RejectedWith(m, "KLT: variances[1]"));
  m = TinyModel();
  m.klt.variances[2] = -1;
  EXPECT_TRUE(RejectedWith(m, "KLT: variances[2]"));
  m = TinyModel();
  m.klt.total_variance = kInf;
  EXPECT_TRUE(RejectedWith(m, "KLT: total_variance"));
}

TEST(ModelValidate, RejectsAModelWithoutTrees) {
  Model m = TinyModel();
  m.trees.clear();
  EXPECT_TRUE(RejectedWith(m, "model has no trees"));
}

TEST(ModelValidate, RejectsATreeWithoutNodes) {
  Model m = TinyModel();
  m.trees[1].nodes.clear();
  m.trees[1].centroids.resize(0, 4);
  EXPECT_TRUE(RejectedWith(m, "tree 1 '~rest': has no nodes"));
}

TEST(ModelValidate, RejectsServedPhonesOutOfRange) {
  Model m = TinyModel();
  m.trees[0].serves.push_back(999);
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa': serves[1] = 999 is not a phone"));
  m.trees[0].serves.back() = -1;
  EXPECT_TRUE(RejectedWith(m, "serves[1] = -1"));
}

TEST(ModelValidate, RejectsCentroidsOfTheWrongShape) {
  Model m = TinyModel();
  m.trees[0].centroids.conservativeResize(2, 4);
  EXPECT_TRUE(
      RejectedWith(m, "tree 0 'aa': centroids are 2 x 4, expected nodes x (K + 1) = 3 x 4"));
  m = TinyModel();
  m.trees[1].centroids = Eigen::RowVector3d(0, 0, 0.5);
  EXPECT_TRUE(RejectedWith(m, "tree 1 '~rest': centroids are 1 x 3"));
}

TEST(ModelValidate, RejectsNonFiniteCentroids) {
  Model m = TinyModel();
  m.trees[0].centroids(1, 2) = kNaN;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 1: centroid column 2 is not finite"));
}

TEST(ModelValidate, RejectsARelativeTimeOutsideTheUnitInterval) {
  Model m = TinyModel();
  m.trees[0].centroids(2, 3) = 1.5;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 2: relative time 1.5"));
  m.trees[0].centroids(2, 3) = -0.01;
  EXPECT_TRUE(RejectedWith(m, "outside [0, 1]"));
  m.trees[0].centroids(2, 3) = 1.0;
  EXPECT_TRUE(m.Validate().ok());
}

TEST(ModelValidate, RejectsAChildIndexOutOfRange) {
  Model m = TinyModel();
  m.trees[0].nodes[0].yes = 3;
  EXPECT_TRUE(RejectedWith(
      m,
      "tree 0 'aa' node 0: yes child 3 is out of range: must be > 0 (after its parent) and < 3"));
  m = TinyModel();
  m.trees[0].nodes[0].no = 1 << 30;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 0: no child 1073741824"));
}

TEST(ModelValidate, RejectsAChildThatDoesNotComeAfterItsParent) {
  Model m = TinyModel();
  m.trees[0].nodes[0].yes = 0;  // a cycle
  EXPECT_TRUE(RejectedWith(
      m, "tree 0 'aa' node 0: yes child 0 is out of range: must be > 0 (after its parent)"));
}

TEST(ModelValidate, RejectsALeafWithChildren) {
  Model m = TinyModel();
  m.trees[0].nodes[1].no = 2;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 1: leaf has yes = -1, no = 2"));
}

TEST(ModelValidate, RejectsAnInternalNodeMissingAChild) {
  Model m = TinyModel();
  m.trees[0].nodes[0].no = -1;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 0: no child -1"));
}

TEST(ModelValidate, RejectsAQuestionIndexOutOfRange) {
  Model m = TinyModel();
  m.trees[0].nodes[0].question = static_cast<int32_t>(m.questions.size());
  EXPECT_TRUE(RejectedWith(
      m, "tree 0 'aa' node 0: question " + std::to_string(m.questions.size()) + " is neither -1"));
  m.trees[0].nodes[0].question = -2;
  EXPECT_TRUE(RejectedWith(m, "node 0: question -2"));
}

TEST(ModelValidate, RejectsANodeWithTwoParents) {
  Model m = TinyModel();
  Tree& t = m.trees[0];
  t.nodes = {{0, 1, 2, 10, 1}, {1, 2, 3, 5, 1}, {-1, -1, -1, 3, 1}, {-1, -1, -1, 2, 1}};
  t.centroids = Eigen::MatrixXd::Constant(4, 4, 0.5);
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 1: yes child 2 is already a child of node 0"));
}

TEST(ModelValidate, RejectsAnUnreachableNode) {
  Model m = TinyModel();
  Tree& t = m.trees[0];
  t.nodes.push_back({-1, -1, -1, 0, 0});
  t.centroids = Eigen::MatrixXd::Constant(4, 4, 0.5);
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 3: is no node's child"));
}

TEST(ModelValidate, RejectsANegativeCount) {
  Model m = TinyModel();
  m.trees[1].nodes[0].count = -1;
  EXPECT_TRUE(RejectedWith(m, "tree 1 '~rest' node 0: count -1 is negative"));
}

TEST(ModelValidate, RejectsANonFiniteImpurity) {
  Model m = TinyModel();
  m.trees[0].nodes[2].impurity = kNaN;
  EXPECT_TRUE(RejectedWith(m, "tree 0 'aa' node 2: impurity"));
}

TEST(ModelValidate, RejectsATreeMapWithoutOneEntryPerPhone) {
  Model m = TinyModel();
  m.tree_for_phone.pop_back();
  EXPECT_TRUE(RejectedWith(m, "tree_for_phone has " + std::to_string(m.phones.size() - 1) +
                                  " entries, expected one per phone"));
}

TEST(ModelValidate, RejectsATreeMapEntryOutOfRange) {
  Model m = TinyModel();
  m.tree_for_phone[3] = 2;
  EXPECT_TRUE(RejectedWith(m, "tree_for_phone[3] (phone 'ah') = 2 is not a tree index (0..1)"));
  m.tree_for_phone[3] = -1;
  EXPECT_TRUE(RejectedWith(m, "tree_for_phone[3] (phone 'ah') = -1"));
}

TEST(ModelValidate, RejectsTrainingEnumsOutOfRange) {
  Model m = TinyModel();
  m.training.event_rule = static_cast<EventRule>(2);
  EXPECT_TRUE(RejectedWith(m, "training options: event_rule 2 is out of range"));
  m = TinyModel();
  m.training.tree.criterion = static_cast<SplitCriterion>(9);
  EXPECT_TRUE(RejectedWith(m, "training options: tree criterion 9"));
}

}  // namespace
}  // namespace lipcart
