// The standard health service and the INT16 encoder's edge cases.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <future>

#include "lipcart/server/chunk_encoder.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::SmallSynthesizer;
using testing::StartTestServer;

// grpc.health.v1.Health/Check through the generic stub, so the test needs no health proto:
// the request is empty and the response's only field is `status` (1 = SERVING).
int HealthStatus(const std::shared_ptr<grpc::Channel>& channel) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::ByteBuffer request, response;
  grpc::Slice empty("");
  request = grpc::ByteBuffer(&empty, 1);
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status s) { done.set_value(s); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) return -static_cast<int>(status.error_code());
  std::vector<grpc::Slice> slices;
  EXPECT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  if (bytes.size() == 2 && bytes[0] == 0x08) return bytes[1];
  return bytes.empty() ? 0 : -100;
}

TEST(Health, IsServingOnceStarted) {
  auto t = StartTestServer();
  EXPECT_EQ(HealthStatus(t.channel), 1);
}

// ServerReflectionInfo with list_services (field 7, empty string) over the async generic
// API; the reply must name the Animator service.
TEST(Reflection, ListsTheAnimatorService) {
  auto t = StartTestServer();
  grpc::GenericStub stub(t.channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  auto step = [&](intptr_t id) {
    EXPECT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(reinterpret_cast<intptr_t>(tag), id);
    return ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(step(1));
  grpc::Slice list_services(std::string("\x3a\x00", 2));
  grpc::ByteBuffer request(&list_services, 1);
  call->Write(request, reinterpret_cast<void*>(2));
  ASSERT_TRUE(step(2));
  grpc::ByteBuffer response;
  call->Read(&response, reinterpret_cast<void*>(3));
  ASSERT_TRUE(step(3));
  call->WritesDone(reinterpret_cast<void*>(4));
  step(4);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  step(5);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_NE(bytes.find("lipcart.v1.Animator"), std::string::npos);
  EXPECT_NE(bytes.find("grpc.health.v1.Health"), std::string::npos);
}

TEST(ChunkEncoder, Int16DecodesAConstantColumnExactlyAndMarksTheLastChunk) {
  SynthesisOptions options;
  options.markers = {0};
  auto stream = SynthesisStream::Create(SmallSynthesizer(), options);
  ASSERT_TRUE(stream.ok());
  const Model& model = SmallSynthesizer()->model();
  // One long silence: the face rests, columns are (nearly) constant.
  ASSERT_TRUE((*stream)->Push("sil", 0, 1'000'000).ok());
  ASSERT_TRUE((*stream)->Finish().ok());
  ChunkEncoder encoder(v1::ENCODING_INT16, 1000, 3, model.frame_rate);
  const uint32_t frames = encoder.Fill(stream->get());
  const v1::FrameChunk& chunk = encoder.chunk();
  EXPECT_EQ(frames, model.frame_rate.FramesCovering(1'000'000));
  EXPECT_TRUE(chunk.last());
  EXPECT_EQ(chunk.total_frames(), frames);
  EXPECT_EQ(chunk.int16_values().size(), size_t{frames} * 3 * 2);
  for (int c = 0; c < 3; ++c) {
    if (chunk.scale(c) == 0) {
      EXPECT_EQ(DecodeInt16(chunk, 0, c), chunk.offset(c));
    }
  }
}

}  // namespace
}  // namespace lipcart::server
