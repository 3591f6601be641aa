// Model::Validate. The rest of model.h (LookupTarget) lives in tree.cc.
#include "lipcart/model.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

namespace lipcart {
namespace {

Status Invalid(std::string m) { return InvalidArgumentError(std::move(m)); }

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// Enums have a fixed uint8_t underlying type, so any byte is a legal (if meaningless) value;
// a loaded file can hold one, and this is where it is caught.
// `where` is a callable giving the message prefix, so messages cost nothing unless needed.
template <typename E, typename W>
Status CheckEnum(const W& where, const char* field, E value, E max_value) {
  const int v = static_cast<int>(value);
  const int max = static_cast<int>(max_value);
  if (v > max) {
    return Invalid(where() + ": " + field + " " + std::to_string(v) + " is out of range (0.." +
                   std::to_string(max) + ")");
  }
  return Status::Ok();
}

Status CheckPhones(const PhoneSet& phones) {
  const std::string err = PhoneSet::Validate(phones.phones());
  if (!err.empty()) return Invalid("phone set: " + err);
  for (PhoneId p = 0; p < phones.size(); ++p) {
    const PhoneFeatures& f = phones.phone(p).features;
    const auto where = [&] { return "phone " + std::to_string(p) + " " + Quoted(phones.name(p)); };
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "kind", f.kind, kMaxPhoneKind));
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "height", f.height, kMaxVowelHeight));
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "backness", f.backness, kMaxVowelBackness));
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "place", f.place, kMaxPlace));
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "manner", f.manner, kMaxManner));
  }
  return Status::Ok();
}

Status CheckMarkers(const std::vector<std::string>& names) {
  std::unordered_map<std::string, size_t> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) return Invalid("marker " + std::to_string(i) + " has an empty name");
    const auto [it, inserted] = seen.emplace(names[i], i);
    if (!inserted) {
      return Invalid("marker name " + Quoted(names[i]) + " appears twice (markers " +
                     std::to_string(it->second) + " and " + std::to_string(i) + ")");
    }
  }
  return Status::Ok();
}

Status CheckQuestions(const QuestionSet& questions, int num_phones) {
  for (size_t i = 0; i < questions.size(); ++i) {
    const Question& q = questions[i];
    const auto where = [&] { return "question " + std::to_string(i) + " " + Quoted(q.name); };
    LIPCART_RETURN_IF_ERROR(CheckEnum(where, "side", q.side, kMaxContextSide));
    if (q.members.size() != static_cast<size_t>(num_phones)) {
      return Invalid(where() + ": has " + std::to_string(q.members.size()) +
                     " members, expected one per phone (" + std::to_string(num_phones) + ")");
    }
    for (size_t p = 0; p < q.members.size(); ++p) {
      if (q.members[p] > 1) {
        return Invalid(where() + ": member " + std::to_string(p) + " is " +
                       std::to_string(q.members[p]) + ", expected 0 or 1");
      }
    }
  }
  return Status::Ok();
}

Status CheckFiniteVector(const char* what, const Eigen::VectorXd& v, bool non_negative) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || (non_negative && v[i] < 0)) {
      return Invalid(std::string("KLT: ") + what + "[" + std::to_string(i) + "] = " + Fmt(v[i]) +
                     (non_negative ? " is not finite and >= 0" : " is not finite"));
    }
  }
  return Status::Ok();
}

Status CheckKlt(const Klt& klt, size_t num_markers) {
  const Eigen::Index d = klt.mean.size();
  const Eigen::Index k = klt.basis.cols();
  if (static_cast<size_t>(d) != 3 * num_markers) {
    return Invalid("KLT: input dims " + std::to_string(d) + " != 3 x " +
                   std::to_string(num_markers) + " markers");
  }
  if (klt.basis.rows() != d) {
    return Invalid("KLT: basis has " + std::to_string(klt.basis.rows()) +
                   " rows, expected input dims " + std::to_string(d));
  }
  if (k < 1 || k > d) {
    return Invalid("KLT: K = " + std::to_string(k) + " is outside 1.." + std::to_string(d));
  }
  if (klt.variances.size() != k) {
    return Invalid("KLT: variances has " + std::to_string(klt.variances.size()) +
                   " values, expected K = " + std::to_string(k));
  }
  LIPCART_RETURN_IF_ERROR(CheckFiniteVector("mean", klt.mean, false));
  for (Eigen::Index c = 0; c < k; ++c) {
    for (Eigen::Index r = 0; r < d; ++r) {
      if (!std::isfinite(klt.basis(r, c))) {
        return Invalid("KLT: basis(" + std::to_string(r) + ", " + std::to_string(c) +
                       ") is not finite");
      }
    }
  }
  LIPCART_RETURN_IF_ERROR(CheckFiniteVector("variances", klt.variances, true));
  if (!std::isfinite(klt.total_variance) || klt.total_variance < 0) {
    return Invalid("KLT: total_variance " + Fmt(klt.total_variance) + " is not finite and >= 0");
  }
  return Status::Ok();
}

// A child must come after its parent (so walks terminate) and have no other parent.
template <typename W>
Status CheckChild(const W& where, const char* which, int32_t child, size_t parent,
                  std::vector<int32_t>* parent_of) {
  const size_t n = parent_of->size();
  if (child <= static_cast<int32_t>(parent) || static_cast<size_t>(child) >= n) {
    return Invalid(where() + ": " + which + " child " + std::to_string(child) +
                   " is out of range: must be > " + std::to_string(parent) +
                   " (after its parent) and < " + std::to_string(n) + " (the node count)");
  }
  int32_t& p = (*parent_of)[static_cast<size_t>(child)];
  if (p >= 0) {
    return Invalid(where() + ": " + which + " child " + std::to_string(child) +
                   " is already a child of node " + std::to_string(p));
  }
  p = static_cast<int32_t>(parent);
  return Status::Ok();
}

Status CheckTree(const Tree& tree, size_t index, int num_phones, size_t num_questions, int k) {
  const std::string name = "tree " + std::to_string(index) + " " + Quoted(tree.name);
  if (tree.nodes.empty()) return Invalid(name + ": has no nodes");
  for (size_t i = 0; i < tree.serves.size(); ++i) {
    if (tree.serves[i] < 0 || tree.serves[i] >= num_phones) {
      return Invalid(name + ": serves[" + std::to_string(i) +
                     "] = " + std::to_string(tree.serves[i]) + " is not a phone (0.." +
                     std::to_string(num_phones - 1) + ")");
    }
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(tree.nodes.size());
  if (tree.centroids.rows() != rows || tree.centroids.cols() != k + 1) {
    return Invalid(name + ": centroids are " + std::to_string(tree.centroids.rows()) + " x " +
                   std::to_string(tree.centroids.cols()) + ", expected nodes x (K + 1) = " +
                   std::to_string(rows) + " x " + std::to_string(k + 1));
  }
  std::vector<int32_t> parent_of(tree.nodes.size(), -1);
  for (size_t i = 0; i < tree.nodes.size(); ++i) {
    const TreeNode& node = tree.nodes[i];
    const auto where = [&] { return name + " node " + std::to_string(i); };
    if (node.count < 0) {
      return Invalid(where() + ": count " + std::to_string(node.count) + " is negative");
    }
    if (!std::isfinite(node.impurity) || node.impurity < 0) {
      return Invalid(where() + ": impurity " + Fmt(node.impurity) + " is not finite and >= 0");
    }
    for (int c = 0; c <= k; ++c) {
      const double v = tree.centroids(static_cast<Eigen::Index>(i), c);
      if (!std::isfinite(v)) {
        return Invalid(where() + ": centroid column " + std::to_string(c) + " is not finite");
      }
    }
    const double t = tree.centroids(static_cast<Eigen::Index>(i), k);
    if (t < 0 || t > 1) {
      return Invalid(where() + ": relative time " + Fmt(t) + " is outside [0, 1]");
    }
    if (node.question == -1) {
      if (node.yes != -1 || node.no != -1) {
        return Invalid(where() + ": leaf has yes = " + std::to_string(node.yes) +
                       ", no = " + std::to_string(node.no) + ", expected -1 for both");
      }
      continue;
    }
    if (node.question < 0 || static_cast<size_t>(node.question) >= num_questions) {
      return Invalid(where() + ": question " + std::to_string(node.question) +
                     " is neither -1 (leaf) nor a question index (0.." +
                     std::to_string(static_cast<int64_t>(num_questions) - 1) + ")");
    }
    LIPCART_RETURN_IF_ERROR(CheckChild(where, "yes", node.yes, i, &parent_of));
    LIPCART_RETURN_IF_ERROR(CheckChild(where, "no", node.no, i, &parent_of));
  }
  for (size_t i = 1; i < parent_of.size(); ++i) {
    if (parent_of[i] < 0) {
      return Invalid(name + " node " + std::to_string(i) + ": is no node's child (unreachable)");
    }
  }
  return Status::Ok();
}

Status CheckTreeMap(const Model& m) {
  const size_t n = static_cast<size_t>(m.phones.size());
  if (m.tree_for_phone.size() != n) {
    return Invalid("tree_for_phone has " + std::to_string(m.tree_for_phone.size()) +
                   " entries, expected one per phone (" + std::to_string(n) + ")");
  }
  for (size_t p = 0; p < n; ++p) {
    const int32_t t = m.tree_for_phone[p];
    if (t < 0 || static_cast<size_t>(t) >= m.trees.size()) {
      return Invalid("tree_for_phone[" + std::to_string(p) + "] (phone " +
                     Quoted(m.phones.name(static_cast<PhoneId>(p))) + ") = " + std::to_string(t) +
                     " is not a tree index (0.." + std::to_string(m.trees.size() - 1) + ")");
    }
  }
  return Status::Ok();
}

}  // namespace

Status Model::Validate() const {
  LIPCART_RETURN_IF_ERROR(CheckPhones(phones));
  if (!frame_rate.valid()) {
    return Invalid("frame rate " + std::to_string(frame_rate.num) + "/" +
                   std::to_string(frame_rate.den) +
                   " is not valid (num and den must be in 1..1000000)");
  }
  LIPCART_RETURN_IF_ERROR(CheckMarkers(marker_names));
  LIPCART_RETURN_IF_ERROR(CheckQuestions(questions, phones.size()));
  LIPCART_RETURN_IF_ERROR(CheckKlt(klt, marker_names.size()));
  if (trees.empty()) return Invalid("model has no trees");
  for (size_t i = 0; i < trees.size(); ++i) {
    LIPCART_RETURN_IF_ERROR(CheckTree(trees[i], i, phones.size(), questions.size(), dims()));
  }
  LIPCART_RETURN_IF_ERROR(CheckTreeMap(*this));
  LIPCART_RETURN_IF_ERROR(ValidateHeadFrame(head_frame, marker_names));
  // Provenance only, but the file stores these enums as bytes, so they must be in range.
  LIPCART_RETURN_IF_ERROR(CheckEnum([] { return std::string("training options"); }, "event_rule",
                                    training.event_rule, kMaxEventRule));
  LIPCART_RETURN_IF_ERROR(CheckEnum([] { return std::string("training options"); },
                                    "tree criterion", training.tree.criterion, kMaxSplitCriterion));
  return Status::Ok();
}

}  // namespace lipcart
