// Helpers for the server tests: a small trained model, an in-process server on port 0,
// and phone sequences.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <vector>

#include "lipcart/client/client.h"
#include "lipcart/server/server.h"
#include "lipcart/synthesizer.h"
#include "lipcart/v1/lipcart.grpc.pb.h"

namespace lipcart::server::testing {

// Trained once per process from 40 reference-speaker utterances.
std::shared_ptr<const Synthesizer> SmallSynthesizer();

// A running server with models "small" (default) and "second", and a stub connected to it.
struct TestServer {
  std::unique_ptr<Server> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Animator::Stub> stub;
};
TestServer StartTestServer(Options options = {});

// "hello world" (models/samples/hello_world.lab) repeated `times`, contiguous, in ticks.
std::vector<TimedPhone> HelloWorld(const Model& model, int times = 1);
void AddPhones(const Model& model, const std::vector<TimedPhone>& phones,
               google::protobuf::RepeatedPtrField<v1::Phone>* out);

// The same phones for the client library, named by the model's phone set.
std::vector<client::TimedPhone> ToClientPhones(const Model& model,
                                               const std::vector<TimedPhone>& phones);

// Runs Animate and collects the chunks; returns the final status.
grpc::Status AnimateAll(v1::Animator::Stub* stub, const v1::AnimateRequest& request,
                        std::vector<v1::FrameChunk>* chunks);
// Sends `messages` on one AnimateStream, half-closes, drains the frames; the final status.
grpc::Status StreamMessages(v1::Animator::Stub* stub,
                            const std::vector<v1::AnimateStreamRequest>& messages,
                            std::chrono::seconds deadline = std::chrono::seconds(10));
// Decodes FLOAT32 chunks into one frame-major vector.
std::vector<float> Concatenate(const std::vector<v1::FrameChunk>& chunks);

}  // namespace lipcart::server::testing
