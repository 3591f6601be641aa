#include "lipcart/server/animator_service.h"

#include "lipcart/server/animate_reactor.h"
#include "lipcart/server/animate_stream_reactor.h"

namespace lipcart::server {

namespace {

const char* KindName(PhoneKind kind) {
  switch (kind) {
    case PhoneKind::kSilence:
      return "silence";
    case PhoneKind::kVowel:
      return "vowel";
    case PhoneKind::kConsonant:
      return "consonant";
  }
  return "consonant";
}

}  // namespace

Status FillModelInfo(const ModelRegistry& registry, const std::string& name, v1::ModelInfo* info) {
  auto synth = registry.Find(name);
  if (!synth.ok()) return synth.status();
  const Model& model = (*synth)->model();
  // The registry's name is what options.model selects (the model file's name when loaded).
  const std::string& key = name.empty() ? registry.default_name() : name;
  info->set_name(key);
  info->set_version(model.version);
  for (const auto& m : model.marker_names) info->add_marker_names(m);
  info->set_dims(static_cast<uint32_t>(model.dims()));
  info->set_values_per_frame(static_cast<uint32_t>(model.output_dims()));
  info->mutable_frame_rate()->set_num(model.frame_rate.num);
  info->mutable_frame_rate()->set_den(model.frame_rate.den);
  for (const Phone& p : model.phones.phones()) {
    v1::PhoneInfo* out = info->add_phones();
    out->set_name(p.name);
    out->set_kind(KindName(p.features.kind));
  }
  v1::TrainingSummary* t = info->mutable_training();
  t->set_utterances(model.summary.utterances);
  t->set_frames(model.summary.frames);
  t->set_phones(model.summary.phones);
  t->set_variance_explained(model.klt.VarianceExplained());
  t->set_corpus_hash(model.summary.corpus_hash);
  t->set_trees(static_cast<uint32_t>(model.trees.size()));
  uint32_t leaves = 0;
  for (const Tree& tree : model.trees) leaves += static_cast<uint32_t>(tree.NumLeaves());
  t->set_leaves(leaves);
  info->set_is_default(key == registry.default_name());
  for (const auto& n : registry.names()) info->add_available_models(n);
  return Status::Ok();
}

grpc::ServerUnaryReactor* AnimatorService::GetModelInfo(grpc::CallbackServerContext* context,
                                                        const v1::GetModelInfoRequest* request,
                                                        v1::ModelInfo* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  const grpc::Status status =
      ToGrpcStatus(FillModelInfo(*ctx_->registry, request->model(), response));
  ctx_->metrics->CallFinished(status.error_code());
  reactor->Finish(status);
  return reactor;
}

grpc::ServerWriteReactor<v1::FrameChunk>* AnimatorService::Animate(
    grpc::CallbackServerContext* context, const v1::AnimateRequest* request) {
  return new AnimateReactor(ctx_, context, *request);
}

grpc::ServerBidiReactor<v1::AnimateStreamRequest, v1::FrameChunk>* AnimatorService::AnimateStream(
    grpc::CallbackServerContext* context) {
  return new AnimateStreamReactor(ctx_, context);
}

}  // namespace lipcart::server
