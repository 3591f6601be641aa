// Conversions between the client's plain types and lipcart.v1 messages, and between
// grpc::Status and client::Status. Internal to lipcart_client (tests use it too).
#pragma once

#include <grpcpp/support/status.h>

#include <vector>

#include "lipcart/client/client.h"
#include "lipcart/v1/lipcart.pb.h"

namespace lipcart::client {

Status FromGrpc(const grpc::Status& status);

void ToProto(const AnimateOptions& options, lipcart::v1::AnimateOptions* out);
void ToProto(const std::vector<TimedPhone>& phones,
             google::protobuf::RepeatedPtrField<lipcart::v1::Phone>* out);

ModelInfo FromProto(const lipcart::v1::ModelInfo& info);

// Decodes a chunk, float or int16 (value = offset[c] + scale[c] * q). Fails with DATA_LOSS
// when the payload's size disagrees with frame_count x values_per_frame.
Status DecodeChunk(const lipcart::v1::FrameChunk& in, Chunk* out);

}  // namespace lipcart::client
