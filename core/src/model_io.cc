// The lipcart model file (docs/model-format.md). The writer stores any Model as it is, valid
// or not, so tests can build broken files; the reader trusts nothing: every read is bounded,
// every count is capped and checked against the bytes left before anything is allocated, and
// the result must pass Model::Validate.
#include "lipcart/model_io.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "byte_io.h"

namespace lipcart {
namespace {

// Sanity caps (docs/model-format.md, "Limits"); far above any real model.
constexpr uint32_t kMaxStringBytes = 4096;
constexpr uint32_t kMaxMarkers = 10'000;
constexpr uint32_t kMaxInputDims = 3 * kMaxMarkers;
constexpr uint32_t kMaxPhones = 1'000;
constexpr uint32_t kMaxQuestions = 100'000;
constexpr uint32_t kMaxTrees = 100'000;
constexpr uint32_t kMaxNodes = 10'000'000;
constexpr uint64_t kMaxFileBytes = uint64_t{1} << 30;

constexpr size_t kHeaderBytes = sizeof(kModelMagic) + 4;
constexpr size_t kSectionHeaderBytes = 4 + 8;
constexpr size_t kTrailerBytes = kSectionHeaderBytes + 8;
constexpr uint64_t kNodeBytes = 4 * 4 + 8;

// A FourCC: the four ASCII bytes in file order, read as a little-endian u32.
constexpr uint32_t Tag(const char (&s)[5]) {
  return static_cast<uint32_t>(static_cast<uint8_t>(s[0])) |
         static_cast<uint32_t>(static_cast<uint8_t>(s[1])) << 8 |
         static_cast<uint32_t>(static_cast<uint8_t>(s[2])) << 16 |
         static_cast<uint32_t>(static_cast<uint8_t>(s[3])) << 24;
}
constexpr uint32_t kTagEnd = Tag("END ");

// "KLT" for printable tags (trailing blanks dropped), else "0x1a2b3c4d".
std::string TagName(uint32_t tag) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>(tag >> (8 * i));
    if (c < 0x20 || c > 0x7e) {
      char hex[16];
      std::snprintf(hex, sizeof(hex), "0x%08x", tag);
      return hex;
    }
    s.push_back(c);
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string Num(uint64_t v) { return std::to_string(v); }
std::string Named(const char* what, uint32_t i, const std::string& name) {
  return std::string(what) + " " + Num(i) + " '" + name + "'";
}

// ---- sections: one writer and one reader each, in the order the writer emits them ----

void WriteInfo(const Model& m, ByteWriter* w) {
  w->String(m.name);
  w->String(m.version);
}
Status ReadInfo(FieldReader& r, Model* m) {
  LIPCART_RETURN_IF_ERROR(r.String("name", &m->name));
  return r.String("version", &m->version);
}

void WriteRate(const Model& m, ByteWriter* w) {
  w->I64(m.frame_rate.num);
  w->I64(m.frame_rate.den);
}
Status ReadRate(FieldReader& r, Model* m) {
  LIPCART_RETURN_IF_ERROR(r.I64("num", &m->frame_rate.num));
  return r.I64("den", &m->frame_rate.den);
}

void WriteMarkers(const Model& m, ByteWriter* w) {
  w->U32(static_cast<uint32_t>(m.marker_names.size()));
  for (const std::string& name : m.marker_names) w->String(name);
}
Status ReadMarkers(FieldReader& r, Model* m) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("marker count", kMaxMarkers, 4, &n));
  m->marker_names.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    r.set_context("marker " + Num(i));
    LIPCART_RETURN_IF_ERROR(r.String("name", &m->marker_names[i]));
  }
  return Status::Ok();
}

void WritePhones(const Model& m, ByteWriter* w) {
  w->U32(static_cast<uint32_t>(m.phones.size()));
  for (const Phone& p : m.phones.phones()) {
    const PhoneFeatures& f = p.features;
    w->String(p.name);
    for (uint8_t b : {static_cast<uint8_t>(f.kind), static_cast<uint8_t>(f.height),
                      static_cast<uint8_t>(f.backness), static_cast<uint8_t>(f.rounded),
                      static_cast<uint8_t>(f.diphthong), static_cast<uint8_t>(f.rhotic),
                      static_cast<uint8_t>(f.place), static_cast<uint8_t>(f.manner),
                      static_cast<uint8_t>(f.voiced), static_cast<uint8_t>(f.syllabic)}) {
      w->U8(b);
    }
  }
}
Status ReadPhones(FieldReader& r, Model* m) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("phone count", kMaxPhones, 4 + 10, &n));
  std::vector<Phone> phones(n);
  for (uint32_t i = 0; i < n; ++i) {
    Phone& p = phones[i];
    PhoneFeatures& f = p.features;
    r.set_context("phone " + Num(i));
    LIPCART_RETURN_IF_ERROR(r.String("name", &p.name));
    r.set_context(Named("phone", i, p.name));
    LIPCART_RETURN_IF_ERROR(r.Enum("kind", kMaxPhoneKind, &f.kind));
    LIPCART_RETURN_IF_ERROR(r.Enum("height", kMaxVowelHeight, &f.height));
    LIPCART_RETURN_IF_ERROR(r.Enum("backness", kMaxVowelBackness, &f.backness));
    LIPCART_RETURN_IF_ERROR(r.Bool("rounded", &f.rounded));
    LIPCART_RETURN_IF_ERROR(r.Bool("diphthong", &f.diphthong));
    LIPCART_RETURN_IF_ERROR(r.Bool("rhotic", &f.rhotic));
    LIPCART_RETURN_IF_ERROR(r.Enum("place", kMaxPlace, &f.place));
    LIPCART_RETURN_IF_ERROR(r.Enum("manner", kMaxManner, &f.manner));
    LIPCART_RETURN_IF_ERROR(r.Bool("voiced", &f.voiced));
    LIPCART_RETURN_IF_ERROR(r.Bool("syllabic", &f.syllabic));
  }
  r.set_context("");
  // PhoneSet's constructor requires a valid list.
  const std::string err = PhoneSet::Validate(phones);
  if (!err.empty()) return r.Invalid(err);
  m->phones = PhoneSet(std::move(phones));
  return Status::Ok();
}

void WriteQuestions(const Model& m, ByteWriter* w) {
  w->U32(static_cast<uint32_t>(m.questions.size()));
  for (const Question& q : m.questions) {
    w->String(q.name);
    w->U8(static_cast<uint8_t>(q.side));
    w->U32(static_cast<uint32_t>(q.members.size()));
    std::string bitmap((q.members.size() + 7) / 8, '\0');
    for (size_t p = 0; p < q.members.size(); ++p) {
      if (q.members[p] != 0) bitmap[p / 8] = static_cast<char>(bitmap[p / 8] | (1 << (p % 8)));
    }
    w->Bytes(bitmap);
  }
}
Status ReadQuestions(FieldReader& r, Model* m) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("question count", kMaxQuestions, 4 + 1 + 4, &n));
  m->questions.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    Question& q = m->questions[i];
    r.set_context("question " + Num(i));
    LIPCART_RETURN_IF_ERROR(r.String("name", &q.name));
    r.set_context(Named("question", i, q.name));
    LIPCART_RETURN_IF_ERROR(r.Enum("side", kMaxContextSide, &q.side));
    uint32_t bits = 0;
    LIPCART_RETURN_IF_ERROR(r.Count("member count", kMaxPhones, 0, &bits));
    std::string_view bitmap;
    LIPCART_RETURN_IF_ERROR(r.Bytes("member bitmap", (uint64_t{bits} + 7) / 8, &bitmap));
    if (bits % 8 != 0 && (static_cast<uint8_t>(bitmap.back()) >> (bits % 8)) != 0) {
      return r.Invalid("member bitmap has bits set past member " + Num(bits - 1));
    }
    q.members.resize(bits);
    for (uint32_t p = 0; p < bits; ++p) {
      q.members[p] = (static_cast<uint8_t>(bitmap[p / 8]) >> (p % 8)) & 1;
    }
  }
  return Status::Ok();
}

// D and K come from the basis; each array carries its own count, so a model whose arrays
// disagree is stored faithfully and refused by name on load.
void WriteKlt(const Model& m, ByteWriter* w) {
  const Klt& k = m.klt;
  w->U32(static_cast<uint32_t>(k.basis.rows()));
  w->U32(static_cast<uint32_t>(k.basis.cols()));
  w->U32(static_cast<uint32_t>(k.mean.size()));
  for (Eigen::Index i = 0; i < k.mean.size(); ++i) w->F64(k.mean[i]);
  w->U32(static_cast<uint32_t>(k.basis.size()));
  for (Eigen::Index c = 0; c < k.basis.cols(); ++c) {
    for (Eigen::Index r = 0; r < k.basis.rows(); ++r) w->F64(k.basis(r, c));
  }
  w->U32(static_cast<uint32_t>(k.variances.size()));
  for (Eigen::Index i = 0; i < k.variances.size(); ++i) w->F64(k.variances[i]);
  w->F64(k.total_variance);
}
Status ReadKlt(FieldReader& r, Model* m) {
  Klt& k = m->klt;
  uint32_t d = 0, dims = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("input dims D", kMaxInputDims, 0, &d));
  LIPCART_RETURN_IF_ERROR(r.Count("K", kMaxInputDims, 0, &dims));
  // Check the file holds the data before allocating D x K doubles.
  LIPCART_RETURN_IF_ERROR(r.Ensure("KLT mean and basis", (uint64_t{d} + uint64_t{d} * dims) * 8));
  k.mean.resize(d);
  LIPCART_RETURN_IF_ERROR(r.Doubles("mean", d, "D = " + Num(d), k.mean.data()));
  k.basis.resize(d, dims);  // column-major, as stored
  LIPCART_RETURN_IF_ERROR(r.Doubles("basis", uint64_t{d} * dims,
                                    "D x K = " + Num(d) + " x " + Num(dims), k.basis.data()));
  k.variances.resize(dims);
  LIPCART_RETURN_IF_ERROR(r.Doubles("variances", dims, "K = " + Num(dims), k.variances.data()));
  return r.F64("total_variance", &k.total_variance);
}

void WriteTrees(const Model& m, ByteWriter* w) {
  w->U32(static_cast<uint32_t>(m.trees.size()));
  for (const Tree& t : m.trees) {
    w->String(t.name);
    w->U32(static_cast<uint32_t>(t.serves.size()));
    for (PhoneId p : t.serves) w->I32(p);
    w->U32(static_cast<uint32_t>(t.nodes.size()));
    for (const TreeNode& n : t.nodes) {
      w->I32(n.question);
      w->I32(n.yes);
      w->I32(n.no);
      w->I32(n.count);
      w->F64(n.impurity);
    }
    w->U32(static_cast<uint32_t>(t.centroids.rows()));
    w->U32(static_cast<uint32_t>(t.centroids.cols()));
    for (Eigen::Index i = 0; i < t.centroids.rows(); ++i) {
      for (Eigen::Index j = 0; j < t.centroids.cols(); ++j) w->F64(t.centroids(i, j));
    }
  }
}
Status ReadTree(FieldReader& r, uint32_t index, Tree* t) {
  r.set_context("tree " + Num(index));
  LIPCART_RETURN_IF_ERROR(r.String("name", &t->name));
  r.set_context(Named("tree", index, t->name));
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("serves count", kMaxPhones, 4, &n));
  t->serves.resize(n);
  for (PhoneId& p : t->serves) LIPCART_RETURN_IF_ERROR(r.I32("serves", &p));
  LIPCART_RETURN_IF_ERROR(r.Count("node count", kMaxNodes, kNodeBytes, &n));
  t->nodes.resize(n);
  for (TreeNode& node : t->nodes) {
    LIPCART_RETURN_IF_ERROR(r.I32("node question", &node.question));
    LIPCART_RETURN_IF_ERROR(r.I32("node yes", &node.yes));
    LIPCART_RETURN_IF_ERROR(r.I32("node no", &node.no));
    LIPCART_RETURN_IF_ERROR(r.I32("node count", &node.count));
    LIPCART_RETURN_IF_ERROR(r.F64("node impurity", &node.impurity));
  }
  uint32_t rows = 0, cols = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("centroid rows", kMaxNodes, 0, &rows));
  LIPCART_RETURN_IF_ERROR(r.Count("centroid cols", kMaxInputDims + 1, 0, &cols));
  LIPCART_RETURN_IF_ERROR(r.Ensure("centroids", uint64_t{rows} * cols * 8));
  t->centroids.resize(rows, cols);
  for (uint32_t i = 0; i < rows; ++i) {
    for (uint32_t j = 0; j < cols; ++j) {
      LIPCART_RETURN_IF_ERROR(r.F64("centroids", &t->centroids(i, j)));
    }
  }
  return Status::Ok();
}
Status ReadTrees(FieldReader& r, Model* m) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("tree count", kMaxTrees, 4 * 5, &n));
  m->trees.resize(n);
  for (uint32_t i = 0; i < n; ++i) LIPCART_RETURN_IF_ERROR(ReadTree(r, i, &m->trees[i]));
  return Status::Ok();
}

void WriteTreeMap(const Model& m, ByteWriter* w) {
  w->U32(static_cast<uint32_t>(m.tree_for_phone.size()));
  for (int32_t t : m.tree_for_phone) w->I32(t);
}
Status ReadTreeMap(FieldReader& r, Model* m) {
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("entry count", kMaxPhones, 4, &n));
  m->tree_for_phone.resize(n);
  for (int32_t& t : m->tree_for_phone) LIPCART_RETURN_IF_ERROR(r.I32("tree index", &t));
  return Status::Ok();
}

void WriteTraining(const Model& m, ByteWriter* w) {
  const TrainingOptions& o = m.training;
  w->I32(o.dims);
  w->F64(o.klt_fraction);
  w->F64(o.time_scale);
  w->F64(o.min_event_excursion_mm);
  w->U8(static_cast<uint8_t>(o.event_rule));
  w->I32(o.tree.min_leaf);
  w->U8(static_cast<uint8_t>(o.tree.criterion));
  w->F64(o.tree.min_relative_gain);
  w->U8(o.tree.remove_used_questions ? 1 : 0);
  w->I32(o.tree.max_depth);
  w->String(o.upper_lip);
  w->String(o.lower_lip);
  w->I32(o.vertical_axis);
  w->I64(o.frame_rate.num);
  w->I64(o.frame_rate.den);
}
Status ReadTraining(FieldReader& r, Model* m) {
  TrainingOptions& o = m->training;
  LIPCART_RETURN_IF_ERROR(r.Int("dims", &o.dims));
  LIPCART_RETURN_IF_ERROR(r.F64("klt_fraction", &o.klt_fraction));
  LIPCART_RETURN_IF_ERROR(r.F64("time_scale", &o.time_scale));
  LIPCART_RETURN_IF_ERROR(r.F64("min_event_excursion_mm", &o.min_event_excursion_mm));
  LIPCART_RETURN_IF_ERROR(r.Enum("event_rule", kMaxEventRule, &o.event_rule));
  LIPCART_RETURN_IF_ERROR(r.Int("tree.min_leaf", &o.tree.min_leaf));
  LIPCART_RETURN_IF_ERROR(r.Enum("tree.criterion", kMaxSplitCriterion, &o.tree.criterion));
  LIPCART_RETURN_IF_ERROR(r.F64("tree.min_relative_gain", &o.tree.min_relative_gain));
  LIPCART_RETURN_IF_ERROR(r.Bool("tree.remove_used_questions", &o.tree.remove_used_questions));
  LIPCART_RETURN_IF_ERROR(r.Int("tree.max_depth", &o.tree.max_depth));
  LIPCART_RETURN_IF_ERROR(r.String("upper_lip", &o.upper_lip));
  LIPCART_RETURN_IF_ERROR(r.String("lower_lip", &o.lower_lip));
  LIPCART_RETURN_IF_ERROR(r.Int("vertical_axis", &o.vertical_axis));
  LIPCART_RETURN_IF_ERROR(r.I64("frame_rate.num", &o.frame_rate.num));
  return r.I64("frame_rate.den", &o.frame_rate.den);
}

void WriteSummary(const Model& m, ByteWriter* w) {
  const TrainingSummary& s = m.summary;
  for (int64_t v :
       {s.utterances, s.frames, s.phones, s.phones_with_event, s.klt_utterances, s.klt_frames}) {
    w->I64(v);
  }
  w->U64(s.corpus_hash);
  w->F64(s.seconds);
}
Status ReadSummary(FieldReader& r, Model* m) {
  TrainingSummary& s = m->summary;
  LIPCART_RETURN_IF_ERROR(r.I64("utterances", &s.utterances));
  LIPCART_RETURN_IF_ERROR(r.I64("frames", &s.frames));
  LIPCART_RETURN_IF_ERROR(r.I64("phones", &s.phones));
  LIPCART_RETURN_IF_ERROR(r.I64("phones_with_event", &s.phones_with_event));
  LIPCART_RETURN_IF_ERROR(r.I64("klt_utterances", &s.klt_utterances));
  LIPCART_RETURN_IF_ERROR(r.I64("klt_frames", &s.klt_frames));
  LIPCART_RETURN_IF_ERROR(r.U64("corpus_hash", &s.corpus_hash));
  return r.F64("seconds", &s.seconds);
}

// HEAD: the head frame of a model trained with --rigid; written only then.
void WriteHead(const Model& m, ByteWriter* w) {
  const HeadFrame& h = m.head_frame;
  w->U32(static_cast<uint32_t>(h.rigid_markers.size()));
  for (const std::string& name : h.rigid_markers) w->String(name);
  w->U32(static_cast<uint32_t>(h.reference.size()));
  for (Eigen::Index i = 0; i < h.reference.size(); ++i) w->F64(h.reference.data()[i]);
}
Status ReadHead(FieldReader& r, Model* m) {
  HeadFrame& h = m->head_frame;
  uint32_t n = 0;
  LIPCART_RETURN_IF_ERROR(r.Count("rigid marker count", kMaxMarkers, 4, &n));
  h.rigid_markers.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    r.set_context("rigid marker " + Num(i));
    LIPCART_RETURN_IF_ERROR(r.String("name", &h.rigid_markers[i]));
  }
  r.set_context("");
  h.reference.resize(3, n);
  return r.Doubles("reference", uint64_t{3} * n, "3 x " + Num(n), h.reference.data());
}

struct SectionSpec {
  uint32_t tag;
  void (*write)(const Model&, ByteWriter*);
  Status (*read)(FieldReader&, Model*);
  bool (*present)(const Model&) = nullptr;  // optional sections: written only when true
};

// Every section of format version 1 is required except HEAD, which models trained without
// head stabilisation omit. The reader needs no particular order.
constexpr SectionSpec kSections[] = {
    {Tag("INFO"), WriteInfo, ReadInfo},
    {Tag("RATE"), WriteRate, ReadRate},
    {Tag("MARK"), WriteMarkers, ReadMarkers},
    {Tag("PHON"), WritePhones, ReadPhones},
    {Tag("QUES"), WriteQuestions, ReadQuestions},
    {Tag("KLT "), WriteKlt, ReadKlt},
    {Tag("TREE"), WriteTrees, ReadTrees},
    {Tag("TMAP"), WriteTreeMap, ReadTreeMap},
    {Tag("TOPT"), WriteTraining, ReadTraining},
    {Tag("SUMM"), WriteSummary, ReadSummary},
    {Tag("HEAD"), WriteHead, ReadHead, [](const Model& m) { return m.head_frame.enabled(); }},
};
constexpr size_t kNumSections = std::size(kSections);

struct FoundSection {
  std::optional<std::string_view> payload;  // first occurrence
  uint64_t offset = 0;                      // of the payload
  uint64_t duplicate_at = 0;                // header offset of a second occurrence, if any
};

// Walks the section headers from the file header to the END trailer, recording the known
// sections and skipping unknown ones.
Status WalkSections(std::string_view bytes, const std::string& src,
                    std::array<FoundSection, kNumSections>* found) {
  ByteReader r(bytes.substr(kHeaderBytes), kHeaderBytes);
  std::string after = "after the header";
  while (true) {
    const uint64_t at = r.offset();
    uint32_t tag = 0;
    uint64_t length = 0;
    if (r.remaining() < kSectionHeaderBytes || !r.U32(&tag) || !r.U64(&length)) {
      return DataLossError(src + ": truncated " + after + ": no END trailer (a section header " +
                           "needs 12 bytes at offset " + Num(at) + ", " + Num(bytes.size() - at) +
                           " left)");
    }
    if (length > r.remaining()) {
      return DataLossError(src + ": truncated in section " + TagName(tag) + ": payload needs " +
                           Num(length) + " bytes at offset " + Num(r.offset()) + ", " +
                           Num(r.remaining()) + " left");
    }
    if (tag == kTagEnd) {
      if (length != 8) {
        return DataLossError(src + ": END trailer has length " + Num(length) + ", expected 8");
      }
      if (r.remaining() != 8) {
        return DataLossError(src + ": " + Num(r.remaining() - 8) +
                             " unexpected bytes after the END trailer");
      }
      return Status::Ok();
    }
    const uint64_t payload_at = r.offset();
    std::string_view payload;
    (void)r.Bytes(length, &payload);
    after = "after section " + TagName(tag);
    const auto* spec = std::find_if(std::begin(kSections), std::end(kSections),
                                    [tag](const SectionSpec& s) { return s.tag == tag; });
    if (spec == std::end(kSections)) continue;  // unknown: written by a newer minor writer
    FoundSection& f = (*found)[static_cast<size_t>(spec - kSections)];
    if (!f.payload) {
      f.payload = payload;
      f.offset = payload_at;
    } else if (f.duplicate_at == 0) {
      f.duplicate_at = at;
    }
  }
}

bool EndsWithTrailer(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes + kTrailerBytes) return false;
  const char* t = bytes.data() + bytes.size() - kTrailerBytes;
  return LoadLe32(t) == kTagEnd && LoadLe64(t + 4) == 8;
}

}  // namespace

std::string SerializeModel(const Model& model) {
  ByteWriter out;
  out.Bytes(std::string_view(kModelMagic, sizeof(kModelMagic)));
  out.U32(kModelFormatVersion);
  for (const SectionSpec& spec : kSections) {
    if (spec.present && !spec.present(model)) continue;
    ByteWriter payload;
    spec.write(model, &payload);
    out.U32(spec.tag);
    out.U64(payload.size());
    out.Bytes(payload.bytes());
  }
  out.U32(kTagEnd);
  out.U64(8);
  out.U64(Fnv1a64(out.bytes()));
  return out.Take();
}

Result<Model> ParseModel(std::string_view bytes, std::string_view source) {
  const std::string src(source);
  const size_t magic_bytes = std::min(bytes.size(), sizeof(kModelMagic));
  if (bytes.substr(0, magic_bytes) != std::string_view(kModelMagic, magic_bytes)) {
    return DataLossError(src + ": not a lipcart model (bad magic)");
  }
  if (bytes.size() < kHeaderBytes) {
    return DataLossError(src + ": truncated in the header: " + Num(bytes.size()) +
                         " bytes, the header needs " + Num(kHeaderBytes));
  }
  const uint32_t version = LoadLe32(bytes.data() + sizeof(kModelMagic));
  if (version == 0) return DataLossError(src + ": format version 0 is not valid (corrupt)");
  if (version > kModelFormatVersion) {
    return InvalidArgumentError(src + ": format version " + Num(version) +
                                " is newer than this build supports (" + Num(kModelFormatVersion) +
                                ")");
  }
  std::array<FoundSection, kNumSections> found;
  if (!EndsWithTrailer(bytes)) {
    // Cut short: the walk says where the data stops.
    LIPCART_RETURN_IF_ERROR(WalkSections(bytes, src, &found));
    return DataLossError(src + ": truncated: the file does not end with the END trailer");
  }
  const size_t body = bytes.size() - 8;
  if (Fnv1a64(bytes.substr(0, body)) != LoadLe64(bytes.data() + body)) {
    return DataLossError(src + ": checksum mismatch (file is corrupt)");
  }
  // From here on the bytes are what some writer produced; errors are inconsistencies.
  LIPCART_RETURN_IF_ERROR(WalkSections(bytes, src, &found));
  Model model;
  for (size_t i = 0; i < kNumSections; ++i) {
    const std::string name = TagName(kSections[i].tag);
    if (!found[i].payload) {
      if (kSections[i].present) continue;  // optional
      return InvalidArgumentError(src + ": missing required section " + name);
    }
    if (found[i].duplicate_at != 0) {
      return InvalidArgumentError(src + ": section " + name + " appears twice (again at offset " +
                                  Num(found[i].duplicate_at) + ")");
    }
    FieldReader reader(src, "section " + name, *found[i].payload, found[i].offset, kMaxStringBytes);
    LIPCART_RETURN_IF_ERROR(kSections[i].read(reader, &model));
    reader.set_context("");
    LIPCART_RETURN_IF_ERROR(reader.Finish());
  }
  const Status valid = model.Validate();
  if (!valid.ok()) return valid.WithContext(src);
  return model;
}

Status WriteModelFile(const Model& model, const std::filesystem::path& path) {
  const std::string target = path.string();
  const Status valid = model.Validate();
  if (!valid.ok()) return valid.WithContext("cannot write " + target + ": invalid model");
  const std::string bytes = SerializeModel(model);
  // Never write a file the loader would refuse (format limits).
  const Result<Model> back = ParseModel(bytes, "cannot write " + target);
  if (!back.ok()) return back.status();
  if (bytes.size() > kMaxFileBytes) {
    return ResourceExhaustedError("cannot write " + target + ": " + Num(bytes.size()) +
                                  " bytes exceed the model file limit of " + Num(kMaxFileBytes));
  }
  return WriteFileAtomically(path, bytes);
}

Result<Model> ReadModelFile(const std::filesystem::path& path) {
  LIPCART_ASSIGN_OR_RETURN(const std::string bytes, ReadFileBytes(path, kMaxFileBytes));
  return ParseModel(bytes, path.string());
}

std::string DefaultModelPath(const std::string& source_dir) {
  if (const char* env = std::getenv("LIPCART_MODEL"); env && *env) return env;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    // Installed: <prefix>/bin/tool -> <prefix>/share/lipcart/models/default.
    candidates.push_back(exe.parent_path().parent_path() /
                         "share/lipcart/models/default/model.lcm");
    // Built in <src>/build/...: some parent holds models/default.
    for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
      candidates.push_back(p / "models/default/model.lcm");
    }
  }
  candidates.push_back(fs::path(source_dir) / "models/default/model.lcm");
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.string();
  }
  return candidates.back().string();
}

}  // namespace lipcart
