// Proto <-> client type conversions and int16 decoding.
#include "convert.h"

#include <cstring>

namespace lipcart::client {

Status FromGrpc(const grpc::Status& status) {
  if (status.ok()) return Status();
  return Status(static_cast<Code>(status.error_code()), status.error_message());
}

void ToProto(const AnimateOptions& options, lipcart::v1::AnimateOptions* out) {
  out->set_model(options.model);
  out->set_frames_per_chunk(options.frames_per_chunk);
  for (const auto& m : options.markers) out->add_markers(m);
  if (options.output_rate) {
    out->mutable_output_rate()->set_num(options.output_rate->num);
    out->mutable_output_rate()->set_den(options.output_rate->den);
  }
  out->set_encoding(options.encoding == Encoding::kInt16 ? lipcart::v1::ENCODING_INT16
                                                         : lipcart::v1::ENCODING_FLOAT32);
  out->set_pacing(options.pacing == Pacing::kRealtime ? lipcart::v1::PACING_REALTIME
                                                      : lipcart::v1::PACING_AS_FAST_AS_POSSIBLE);
}

void ToProto(const std::vector<TimedPhone>& phones,
             google::protobuf::RepeatedPtrField<lipcart::v1::Phone>* out) {
  out->Reserve(out->size() + static_cast<int>(phones.size()));
  for (const auto& p : phones) {
    auto* phone = out->Add();
    phone->set_phone(p.name);
    phone->mutable_ticks()->set_start(p.start);
    phone->mutable_ticks()->set_end(p.end);
  }
}

ModelInfo FromProto(const lipcart::v1::ModelInfo& info) {
  ModelInfo out;
  out.name = info.name();
  out.version = info.version();
  out.marker_names.assign(info.marker_names().begin(), info.marker_names().end());
  out.dims = static_cast<int>(info.dims());
  out.values_per_frame = static_cast<int>(info.values_per_frame());
  if (info.has_frame_rate()) out.frame_rate = {info.frame_rate().num(), info.frame_rate().den()};
  for (const auto& p : info.phones()) out.phones.emplace_back(p.name(), p.kind());
  out.is_default = info.is_default();
  out.available_models.assign(info.available_models().begin(), info.available_models().end());
  return out;
}

Status DecodeChunk(const lipcart::v1::FrameChunk& in, Chunk* out) {
  out->first_frame = in.first_frame();
  out->first_frame_seconds = in.first_frame_seconds();
  out->frame_count = static_cast<int>(in.frame_count());
  out->values_per_frame = static_cast<int>(in.values_per_frame());
  out->last = in.last();
  out->total_frames = in.total_frames();
  const size_t vpf = in.values_per_frame();
  const size_t n = static_cast<size_t>(in.frame_count()) * vpf;
  if (in.values_size() > 0 || in.int16_values().empty()) {
    if (static_cast<size_t>(in.values_size()) != n) {
      return Status(Code::kDataLoss, "chunk at frame " + std::to_string(in.first_frame()) +
                                         " has " + std::to_string(in.values_size()) +
                                         " floats, expected " + std::to_string(n));
    }
    out->values.assign(in.values().begin(), in.values().end());
    return Status();
  }
  const std::string& bytes = in.int16_values();
  if (bytes.size() != 2 * n || static_cast<size_t>(in.scale_size()) != vpf ||
      static_cast<size_t>(in.offset_size()) != vpf) {
    return Status(Code::kDataLoss,
                  "int16 chunk at frame " + std::to_string(in.first_frame()) + " has " +
                      std::to_string(bytes.size()) + " bytes, " + std::to_string(in.scale_size()) +
                      " scales and " + std::to_string(in.offset_size()) + " offsets for " +
                      std::to_string(in.frame_count()) + " x " + std::to_string(vpf) + " values");
  }
  out->values.resize(n);
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  for (size_t i = 0; i < n; ++i) {
    // Little-endian on the wire whatever the host's byte order.
    const auto q = static_cast<int16_t>(static_cast<uint16_t>(b[2 * i] | (b[2 * i + 1] << 8)));
    const size_t c = i % vpf;
    out->values[i] = in.offset(static_cast<int>(c)) + in.scale(static_cast<int>(c)) * q;
  }
  return Status();
}

}  // namespace lipcart::client
