// Client::Health: grpc.health.v1.Health/Check through a generic stub, so the client needs
// no generated health code. The two messages are tiny and encoded by hand:
//   HealthCheckRequest  { string service = 1; }               -> 0x0a <len> <bytes>
//   HealthCheckResponse { ServingStatus status = 1; (enum) }  -> 0x08 <varint>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <future>

#include "client_impl.h"
#include "convert.h"
#include "lipcart/client/client.h"

namespace lipcart::client {
namespace {

std::string EncodeRequest(const std::string& service) {
  std::string out;
  if (service.empty()) return out;
  out.push_back(0x0a);
  for (size_t n = service.size();; n >>= 7) {  // length as a varint
    if (n < 0x80) {
      out.push_back(static_cast<char>(n));
      break;
    }
    out.push_back(static_cast<char>((n & 0x7f) | 0x80));
  }
  return out + service;
}

// Returns the status enum value, 0 (UNKNOWN) if absent; -1 on a malformed message.
int DecodeStatus(const std::string& bytes) {
  size_t i = 0;
  int status = 0;
  while (i < bytes.size()) {
    const auto key = static_cast<unsigned char>(bytes[i++]);
    if ((key & 7) == 0) {  // varint
      uint64_t v = 0;
      for (int shift = 0; i < bytes.size() && shift < 64; shift += 7) {
        const auto b = static_cast<unsigned char>(bytes[i++]);
        v |= static_cast<uint64_t>(b & 0x7f) << shift;
        if (!(b & 0x80)) break;
      }
      if ((key >> 3) == 1) status = static_cast<int>(v);
    } else if ((key & 7) == 2) {  // skip length-delimited fields of newer versions
      if (i >= bytes.size()) return -1;
      const auto len = static_cast<unsigned char>(bytes[i++]);
      i += len;
    } else {
      return -1;
    }
  }
  return status;
}

}  // namespace

Result<std::string> Client::Health(const std::string& service) const {
  grpc::GenericStub stub(impl_->channel);
  grpc::ClientContext ctx;
  impl_->SetDeadline(&ctx, {});
  const std::string request_bytes = EncodeRequest(service);
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status s) { done.set_value(std::move(s)); });
  const grpc::Status st = done.get_future().get();
  if (!st.ok()) return FromGrpc(st);
  std::vector<grpc::Slice> slices;
  if (!response.Dump(&slices).ok()) return Status(Code::kDataLoss, "unreadable health reply");
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  switch (DecodeStatus(bytes)) {
    case 0:
      return std::string("UNKNOWN");
    case 1:
      return std::string("SERVING");
    case 2:
      return std::string("NOT_SERVING");
    case 3:
      return std::string("SERVICE_UNKNOWN");
    default:
      return Status(Code::kDataLoss, "malformed grpc.health.v1 HealthCheckResponse");
  }
}

}  // namespace lipcart::client
