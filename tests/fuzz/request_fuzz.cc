// libFuzzer target: a serialized lipcart.v1.AnimateRequest, taken through what
// AnimateReactor::Start and the frame pump do with it (server/src/animate_reactor.cc):
// ResolveOptions, PushPhones into a SynthesisStream, Finish, then ChunkEncoder::Fill.
// The model is tests/core/test_models.h's TinyModel (3 markers, every English phone).
#include <google/protobuf/stubs/logging.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "lipcart/server/chunk_encoder.h"
#include "lipcart/server/model_registry.h"
#include "lipcart/server/options.h"
#include "lipcart/server/validation.h"
#include "lipcart/v1/lipcart.pb.h"
#include "test_models.h"

namespace {

const lipcart::server::ModelRegistry& Registry() {
  static const auto* registry = [] {
    auto* r = new lipcart::server::ModelRegistry;
    if (!r->Add("tiny", lipcart::testing::TinySynthesizer()).ok()) __builtin_trap();
    return r;
  }();
  return *registry;
}

// The server's limits, except a shorter utterance so one input costs milliseconds.
lipcart::server::Limits FuzzLimits() {
  lipcart::server::Limits limits;
  limits.max_phones = 1000;
  limits.max_duration_seconds = 20;
  return limits;
}

}  // namespace

// Protobuf logs every string field that is not UTF-8; that is expected input here.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lipcart::v1::AnimateRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  const lipcart::server::Limits limits = FuzzLimits();
  auto config = lipcart::server::ResolveOptions(request.options(), Registry(), limits);
  if (!config.ok()) {
    (void)lipcart::server::ToGrpcStatus(config.status());
    return 0;
  }
  if (request.phones_size() == 0 || request.phones_size() > limits.max_phones) return 0;
  auto stream = lipcart::SynthesisStream::Create(config->synthesizer, config->synthesis);
  if (!stream.ok()) return 0;
  lipcart::Status pushed = lipcart::server::PushPhones(request.phones(), limits, stream->get());
  if (!pushed.ok()) {
    (void)lipcart::server::ToGrpcStatus(pushed);
    return 0;
  }
  if (!(*stream)->Finish().ok()) return 0;
  lipcart::server::ChunkEncoder encoder(config->encoding, config->frames_per_chunk,
                                        (*stream)->frame_dims(), (*stream)->rate());
  // At most ~20k frames per input (high output rates make many).
  int64_t taken = 0;
  while (!(*stream)->done() && taken < 20'000) {
    const uint32_t n = encoder.Fill(stream->get());
    if (n == 0) __builtin_trap();  // a finished stream always has a next frame
    taken += n;
  }
  return 0;
}
