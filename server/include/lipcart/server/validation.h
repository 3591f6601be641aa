// Request validation: proto options and phones -> core types, with INVALID_ARGUMENT (or
// NOT_FOUND for an unknown model) messages that name the field and phone index, e.g.
// "phones[3] ('xx'): unknown phone ...". Errors are lipcart::Status values; the RPC edge
// converts them once with ToGrpcStatus.
#pragma once

#include <grpcpp/support/status.h>

#include <cstdint>
#include <memory>

#include "lipcart/server/model_registry.h"
#include "lipcart/server/options.h"
#include "lipcart/status.h"
#include "lipcart/synthesizer.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server {

// Everything one streaming call needs, resolved from its AnimateOptions.
struct CallConfig {
  std::shared_ptr<const Synthesizer> synthesizer;
  SynthesisOptions synthesis;
  uint32_t frames_per_chunk = 30;
  v1::Encoding encoding = v1::ENCODING_FLOAT32;
  bool realtime = false;
};

Result<CallConfig> ResolveOptions(const v1::AnimateOptions& options, const ModelRegistry& registry,
                                  const Limits& limits);

// Converts and pushes `phones`, which are phones [first_index, first_index + size) of the
// call, into `stream`. Stops at the first bad phone; the stream keeps what was pushed.
Status PushPhones(const google::protobuf::RepeatedPtrField<v1::Phone>& phones, const Limits& limits,
                  SynthesisStream* stream);

// The span of `phone` in ticks; `index` is its position in the call, for messages.
Status PhoneSpanTicks(const v1::Phone& phone, int64_t index, Ticks* start, Ticks* end);

// Core's "phone N ..." wording rewritten to the API's "phones[N] ...".
std::string ApiPhoneMessage(const std::string& core_message);

// The one mapping from lipcart::Status to grpc::Status.
grpc::Status ToGrpcStatus(const Status& status);

}  // namespace lipcart::server
