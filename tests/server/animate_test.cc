// Animate and AnimateStream give exactly the offline synthesizer's frames.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "lipcart/server/chunk_encoder.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::AddPhones;
using testing::AnimateAll;
using testing::Concatenate;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;

bool BitIdentical(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(Animate, EqualsOfflineSynthesisBitForBitWithFloat32) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model, 3);
  auto offline = SynthesizeFrames(SmallSynthesizer(), phones);
  ASSERT_TRUE(offline.ok()) << offline.status().ToString();

  v1::AnimateRequest request;
  request.mutable_options()->set_frames_per_chunk(7);
  AddPhones(model, phones, request.mutable_phones());
  std::vector<v1::FrameChunk> chunks;
  const grpc::Status status = AnimateAll(t.stub.get(), request, &chunks);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(BitIdentical(Concatenate(chunks), *offline));

  const auto vpf = static_cast<uint32_t>(model.output_dims());
  const FrameRate rate = model.frame_rate;
  int64_t next = 0;
  for (size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(chunks[i].first_frame(), next);
    EXPECT_DOUBLE_EQ(chunks[i].first_frame_seconds(), rate.FrameSeconds(next));
    EXPECT_EQ(chunks[i].values_per_frame(), vpf);
    EXPECT_LE(chunks[i].frame_count(), 7u);
    EXPECT_EQ(chunks[i].last(), i + 1 == chunks.size());
    next += chunks[i].frame_count();
  }
  EXPECT_EQ(chunks.back().total_frames(), next);
  EXPECT_EQ(next, rate.FramesCovering(phones.back().end));
}

TEST(Animate, AcceptsSecondsAndTheDefaultChunkSize) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model);
  v1::AnimateRequest request;
  for (const auto& p : phones) {
    v1::Phone* phone = request.add_phones();
    phone->set_phone(model.phones.name(p.phone));
    phone->mutable_seconds()->set_start(TicksToSeconds(p.start));
    phone->mutable_seconds()->set_end(TicksToSeconds(p.end));
  }
  std::vector<v1::FrameChunk> chunks;
  ASSERT_TRUE(AnimateAll(t.stub.get(), request, &chunks).ok());
  EXPECT_EQ(chunks.front().frame_count(), 30u);
  EXPECT_TRUE(BitIdentical(Concatenate(chunks), *SynthesizeFrames(SmallSynthesizer(), phones)));
}

TEST(Animate, MarkerSubsetAndOutputRateMatchTheSameCoreOptions) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model);
  SynthesisOptions options;
  options.markers = {5, 0, 9};
  options.output_rate = FrameRate{30, 1};
  auto offline = SynthesizeFrames(SmallSynthesizer(), phones, options);
  ASSERT_TRUE(offline.ok());

  v1::AnimateRequest request;
  for (int m : options.markers) request.mutable_options()->add_markers(model.marker_names[m]);
  request.mutable_options()->mutable_output_rate()->set_num(30);
  request.mutable_options()->mutable_output_rate()->set_den(1);
  request.mutable_options()->set_model("second");
  AddPhones(model, phones, request.mutable_phones());
  std::vector<v1::FrameChunk> chunks;
  ASSERT_TRUE(AnimateAll(t.stub.get(), request, &chunks).ok());
  EXPECT_EQ(chunks.front().values_per_frame(), 9u);
  EXPECT_TRUE(BitIdentical(Concatenate(chunks), *offline));
  EXPECT_EQ(chunks.back().total_frames(), (FrameRate{30, 1}.FramesCovering(phones.back().end)));
}

TEST(Animate, Int16IsWithinTheDocumentedBoundOfFloat32) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model, 2);
  auto offline = SynthesizeFrames(SmallSynthesizer(), phones);
  ASSERT_TRUE(offline.ok());
  v1::AnimateRequest request;
  request.mutable_options()->set_encoding(v1::ENCODING_INT16);
  AddPhones(model, phones, request.mutable_phones());
  std::vector<v1::FrameChunk> chunks;
  ASSERT_TRUE(AnimateAll(t.stub.get(), request, &chunks).ok());

  const uint32_t vpf = chunks.front().values_per_frame();
  double worst_ratio = 0;
  for (const auto& c : chunks) {
    ASSERT_EQ(c.values_size(), 0);
    ASSERT_EQ(c.int16_values().size(), size_t{c.frame_count()} * vpf * 2);
    ASSERT_EQ(c.scale_size(), static_cast<int>(vpf));
    for (uint32_t f = 0; f < c.frame_count(); ++f) {
      for (uint32_t col = 0; col < vpf; ++col) {
        const float exact = (*offline)[(c.first_frame() + f) * vpf + col];
        const float decoded = DecodeInt16(c, f, col);
        // The bound: scale / 2, plus float32 rounding of the decode.
        const double bound = c.scale(col) / 2.0 + 4 * 1.2e-7 * std::fabs(exact);
        ASSERT_LE(std::fabs(decoded - exact), bound) << "frame " << c.first_frame() + f;
        if (c.scale(col) > 0) {
          worst_ratio = std::max<double>(worst_ratio, std::fabs(decoded - exact) / c.scale(col));
        }
      }
    }
  }
  RecordProperty("worst_error_in_scales", std::to_string(worst_ratio));
}

TEST(AnimateStream, OnePhonePerMessageEqualsAnimate) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model, 3);
  v1::AnimateRequest request;
  request.mutable_options()->set_frames_per_chunk(16);
  AddPhones(model, phones, request.mutable_phones());
  std::vector<v1::FrameChunk> animate;
  ASSERT_TRUE(AnimateAll(t.stub.get(), request, &animate).ok());

  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  auto stream = t.stub->AnimateStream(&context);
  for (size_t i = 0; i < phones.size(); ++i) {
    v1::AnimateStreamRequest message;
    if (i == 0) message.mutable_options()->set_frames_per_chunk(16);
    AddPhones(model, {phones[i]}, message.mutable_phones());
    ASSERT_TRUE(stream->Write(message));
  }
  ASSERT_TRUE(stream->WritesDone());
  std::vector<v1::FrameChunk> streamed;
  v1::FrameChunk chunk;
  while (stream->Read(&chunk)) streamed.push_back(chunk);
  const grpc::Status status = stream->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(BitIdentical(Concatenate(streamed), Concatenate(animate)));
  EXPECT_TRUE(streamed.back().last());
  EXPECT_EQ(streamed.back().total_frames(), animate.back().total_frames());
  int64_t next = 0;
  for (const auto& c : streamed) {
    EXPECT_EQ(c.first_frame(), next);
    next += c.frame_count();
  }
}

TEST(AnimateStream, SendsFramesBeforeTheInputEnds) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model, 2);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  auto stream = t.stub->AnimateStream(&context);
  v1::AnimateStreamRequest message;
  message.mutable_options()->set_frames_per_chunk(1);
  AddPhones(model, std::vector<TimedPhone>(phones.begin(), phones.begin() + 10),
            message.mutable_phones());
  ASSERT_TRUE(stream->Write(message));
  v1::FrameChunk chunk;
  ASSERT_TRUE(stream->Read(&chunk));  // arrives while the stream is still open
  EXPECT_EQ(chunk.first_frame(), 0);
  EXPECT_FALSE(chunk.last());
  context.TryCancel();
  while (stream->Read(&chunk)) {
  }
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST(Animate, RealtimePacingSendsEachChunkWhenItsFirstFrameIsDue) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  const auto phones = HelloWorld(model);  // 1.36 s, 82 frames: chunks at frames 0, 30, 60
  v1::AnimateRequest request;
  request.mutable_options()->set_pacing(v1::PACING_REALTIME);
  request.mutable_options()->set_frames_per_chunk(30);
  AddPhones(model, phones, request.mutable_phones());
  grpc::ClientContext context;
  const auto start = std::chrono::steady_clock::now();
  auto reader = t.stub->Animate(&context, request);
  v1::FrameChunk chunk;
  std::vector<float> values;
  while (reader->Read(&chunk)) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double first_due = model.frame_rate.FrameSeconds(chunk.first_frame());
    EXPECT_GE(elapsed + 1e-3, first_due) << "chunk at frame " << chunk.first_frame();
    // Holding a chunk until its last frame is due would be 0.48 s later; 0.3 s is slack
    // for a loaded machine that still tells the two apart.
    EXPECT_LT(elapsed, first_due + 0.3) << "chunk at frame " << chunk.first_frame();
    values.insert(values.end(), chunk.values().begin(), chunk.values().end());
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_TRUE(BitIdentical(values, *SynthesizeFrames(SmallSynthesizer(), phones)));
}

TEST(GetModelInfo, DescribesTheModelAndListsEveryLoadedModel) {
  auto t = StartTestServer();
  const Model& model = SmallSynthesizer()->model();
  grpc::ClientContext context;
  v1::GetModelInfoRequest request;
  v1::ModelInfo info;
  ASSERT_TRUE(t.stub->GetModelInfo(&context, request, &info).ok());
  EXPECT_EQ(info.name(), "small");
  EXPECT_TRUE(info.is_default());
  EXPECT_EQ(info.marker_names_size(), static_cast<int>(model.marker_names.size()));
  EXPECT_EQ(info.values_per_frame(), static_cast<uint32_t>(model.output_dims()));
  EXPECT_EQ(info.dims(), static_cast<uint32_t>(model.dims()));
  EXPECT_EQ(info.frame_rate().num(), 60000);
  EXPECT_EQ(info.frame_rate().den(), 1001);
  EXPECT_EQ(info.phones_size(), model.phones.size());
  EXPECT_EQ(info.training().utterances(), model.summary.utterances);
  EXPECT_EQ(info.training().trees(), model.trees.size());
  EXPECT_GT(info.training().leaves(), 0u);
  EXPECT_GT(info.training().variance_explained(), 0.5);
  EXPECT_EQ(info.available_models_size(), 2);

  grpc::ClientContext second_context;
  request.set_model("second");
  ASSERT_TRUE(t.stub->GetModelInfo(&second_context, request, &info).ok());
  EXPECT_FALSE(info.is_default());
  grpc::ClientContext missing_context;
  request.set_model("nope");
  EXPECT_EQ(t.stub->GetModelInfo(&missing_context, request, &info).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace lipcart::server
