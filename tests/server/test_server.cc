#include "test_server.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "lipcart/corpus.h"
#include "lipcart/questions.h"
#include "lipcart/refspeaker/reference_speaker.h"
#include "lipcart/trainer.h"

namespace lipcart::server::testing {

std::shared_ptr<const Synthesizer> SmallSynthesizer() {
  static const std::shared_ptr<const Synthesizer> synth = [] {
    const PhoneSet& phones = DefaultEnglishPhoneSet();
    std::vector<Utterance> utterances;
    for (int i = 0; i < 40; ++i) {
      char id[16];
      std::snprintf(id, sizeof id, "u%04d", i);
      auto u = refspeaker::Speak(id, refspeaker::RandomPhoneSequence(8, 7 + i), 7 + i);
      EXPECT_TRUE(u.ok()) << u.status().ToString();
      auto timed = LabelsToPhones(u->labels, phones, id);
      utterances.push_back({u->id, std::move(u->track), std::move(timed).value()});
    }
    auto corpus = MakeCorpus(std::move(utterances), CorpusOptions{});
    EXPECT_TRUE(corpus.ok()) << corpus.status().ToString();
    auto model = Train(*corpus, phones, DefaultQuestions(phones), TrainingOptions{});
    EXPECT_TRUE(model.ok()) << model.status().ToString();
    model->name = "small";
    return std::make_shared<const Synthesizer>(std::make_shared<const Model>(*model));
  }();
  return synth;
}

TestServer StartTestServer(Options options) {
  options.listen_address = "127.0.0.1:0";
  options.log_level = "warn";
  ModelRegistry registry;
  EXPECT_TRUE(registry.Add("small", SmallSynthesizer()).ok());
  EXPECT_TRUE(registry.Add("second", SmallSynthesizer()).ok());
  auto server = Server::BuildAndStart(options, std::move(registry));
  EXPECT_TRUE(server.ok()) << server.status().ToString();
  TestServer t;
  t.server = std::move(server).value();
  t.channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(t.server->port()),
                                  grpc::InsecureChannelCredentials());
  t.stub = v1::Animator::NewStub(t.channel);
  return t;
}

std::vector<TimedPhone> HelloWorld(const Model& model, int times) {
  static const std::pair<const char*, Ticks> kPhones[] = {
      {"sil", 2500000}, {"hh", 800000},  {"ah", 600000}, {"l", 800000},  {"ow", 1700000},
      {"w", 800000},    {"er", 1600000}, {"l", 800000},  {"d", 1000000}, {"sil", 3000000}};
  std::vector<TimedPhone> out;
  Ticks t = 0;
  for (int r = 0; r < times; ++r) {
    for (const auto& [name, duration] : kPhones) {
      out.push_back({*model.phones.Find(name), t, t + duration});
      t += duration;
    }
  }
  return out;
}

void AddPhones(const Model& model, const std::vector<TimedPhone>& phones,
               google::protobuf::RepeatedPtrField<v1::Phone>* out) {
  for (const auto& p : phones) {
    v1::Phone* phone = out->Add();
    phone->set_phone(model.phones.name(p.phone));
    phone->mutable_ticks()->set_start(p.start);
    phone->mutable_ticks()->set_end(p.end);
  }
}

std::vector<client::TimedPhone> ToClientPhones(const Model& model,
                                               const std::vector<TimedPhone>& phones) {
  std::vector<client::TimedPhone> out;
  for (const auto& p : phones) out.push_back({model.phones.name(p.phone), p.start, p.end});
  return out;
}

grpc::Status AnimateAll(v1::Animator::Stub* stub, const v1::AnimateRequest& request,
                        std::vector<v1::FrameChunk>* chunks) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  auto reader = stub->Animate(&context, request);
  v1::FrameChunk chunk;
  while (reader->Read(&chunk)) chunks->push_back(chunk);
  return reader->Finish();
}

grpc::Status StreamMessages(v1::Animator::Stub* stub,
                            const std::vector<v1::AnimateStreamRequest>& messages,
                            std::chrono::seconds deadline) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + deadline);
  auto stream = stub->AnimateStream(&context);
  for (const auto& m : messages) {
    if (!stream->Write(m)) break;
  }
  stream->WritesDone();
  v1::FrameChunk chunk;
  while (stream->Read(&chunk)) {
  }
  return stream->Finish();
}

std::vector<float> Concatenate(const std::vector<v1::FrameChunk>& chunks) {
  std::vector<float> out;
  for (const auto& c : chunks) out.insert(out.end(), c.values().begin(), c.values().end());
  return out;
}

}  // namespace lipcart::server::testing
