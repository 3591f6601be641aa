// Client: connection, GetModelInfo and the unary-request Animate call.
#include "lipcart/client/client.h"

#include <grpcpp/grpcpp.h>

#include "client_impl.h"
#include "convert.h"
#include "lipcart/client/channel.h"

namespace lipcart::client {

const char* CodeName(Code code) {
  static const char* const kNames[] = {"OK",
                                       "CANCELLED",
                                       "UNKNOWN",
                                       "INVALID_ARGUMENT",
                                       "DEADLINE_EXCEEDED",
                                       "NOT_FOUND",
                                       "ALREADY_EXISTS",
                                       "PERMISSION_DENIED",
                                       "RESOURCE_EXHAUSTED",
                                       "FAILED_PRECONDITION",
                                       "ABORTED",
                                       "OUT_OF_RANGE",
                                       "UNIMPLEMENTED",
                                       "INTERNAL",
                                       "UNAVAILABLE",
                                       "DATA_LOSS",
                                       "UNAUTHENTICATED"};
  const int i = static_cast<int>(code);
  return i >= 0 && i <= 16 ? kNames[i] : "UNKNOWN";
}

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(CodeName(code_)) + ": " + message_;
}

Result<Client> Client::Connect(std::string address, ClientOptions options) {
  if (address.empty()) return Status(Code::kInvalidArgument, "empty server address");
  if (options.default_deadline.count() <= 0) {
    return Status(Code::kInvalidArgument, "ClientOptions::default_deadline must be positive");
  }
  auto channel = CreateChannel(address, options);
  if (!channel.ok()) return channel.status();
  auto impl = std::make_shared<Impl>();
  impl->address = std::move(address);
  impl->options = options;
  impl->channel = std::move(channel).value();
  impl->stub = lipcart::v1::Animator::NewStub(impl->channel);
  if (options.connect_timeout.count() > 0 &&
      !impl->channel->WaitForConnected(std::chrono::system_clock::now() +
                                       options.connect_timeout)) {
    return Status(Code::kUnavailable, "could not connect to " + impl->address + " within " +
                                          std::to_string(options.connect_timeout.count()) + " ms");
  }
  return Client(std::move(impl));
}

const std::string& Client::address() const { return impl_->address; }

Result<ModelInfo> Client::Info(const std::string& model) const {
  grpc::ClientContext ctx;
  impl_->SetDeadline(&ctx, {});
  lipcart::v1::GetModelInfoRequest request;
  request.set_model(model);
  lipcart::v1::ModelInfo reply;
  const grpc::Status st = impl_->stub->GetModelInfo(&ctx, request, &reply);
  if (!st.ok()) return FromGrpc(st);
  ModelInfo info = FromProto(reply);
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->info_cache[model] = info;
  return info;
}

Status Client::Animate(const std::vector<TimedPhone>& phones, const AnimateOptions& options,
                       const ChunkCallback& on_chunk) const {
  grpc::ClientContext ctx;
  impl_->SetDeadline(&ctx, options.deadline);
  lipcart::v1::AnimateRequest request;
  ToProto(options, request.mutable_options());
  ToProto(phones, request.mutable_phones());
  auto reader = impl_->stub->Animate(&ctx, request);
  lipcart::v1::FrameChunk message;
  Chunk chunk;
  Status failure;
  while (reader->Read(&message)) {
    failure = DecodeChunk(message, &chunk);
    if (failure.ok()) failure = on_chunk(chunk);
    if (!failure.ok()) {
      // Stop the server's work, then drain so Finish() does not block on unread messages.
      ctx.TryCancel();
      while (reader->Read(&message)) {
      }
      (void)reader->Finish();
      return failure;
    }
  }
  return FromGrpc(reader->Finish());
}

Result<Frames> Client::Animate(const std::vector<TimedPhone>& phones,
                               const AnimateOptions& options) const {
  Frames frames;
  // Names and rate: the options say them, or the model's info does.
  std::optional<ModelInfo> info;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    auto it = impl_->info_cache.find(options.model);
    if (it != impl_->info_cache.end()) info = it->second;
  }
  if (!info && (options.markers.empty() || !options.output_rate)) {
    auto fetched = Info(options.model);
    if (!fetched.ok()) return fetched.status();
    info = std::move(fetched).value();
  }
  frames.marker_names = options.markers.empty() ? info->marker_names : options.markers;
  frames.rate = options.output_rate ? *options.output_rate : info->frame_rate;
  frames.values_per_frame = 3 * static_cast<int>(frames.marker_names.size());
  int64_t expected = 0;
  const Status st = Animate(phones, options, [&](const Chunk& c) -> Status {
    if (c.values_per_frame != frames.values_per_frame) {
      return Status(Code::kDataLoss, "chunk has " + std::to_string(c.values_per_frame) +
                                         " values per frame, expected " +
                                         std::to_string(frames.values_per_frame));
    }
    if (c.first_frame != expected) {
      return Status(Code::kDataLoss, "chunk starts at frame " + std::to_string(c.first_frame) +
                                         ", expected " + std::to_string(expected));
    }
    frames.values.insert(frames.values.end(), c.values.begin(), c.values.end());
    expected += c.frame_count;
    return Status();
  });
  if (!st.ok()) return st;
  return frames;
}

}  // namespace lipcart::client
