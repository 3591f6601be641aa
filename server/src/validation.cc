#include "lipcart/server/validation.h"

#include <cctype>
#include <cmath>
#include <string>

namespace lipcart::server {

namespace {

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string FormatSeconds(double s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.7g s", s);
  return buf;
}

// Seconds -> ticks, rounded to the nearest 100 ns. Rejects NaN, infinities and values whose
// tick count could overflow, before any conversion can be undefined.
Status SecondsToTicks(double seconds, const std::string& field, Ticks* out) {
  if (!std::isfinite(seconds)) {
    return InvalidArgumentError(field + " is " + (std::isnan(seconds) ? "NaN" : "infinite") +
                                " (seconds must be finite)");
  }
  if (std::fabs(seconds) > TicksToSeconds(kMaxPhoneTime) * 2) {
    return InvalidArgumentError(field + " " + FormatSeconds(seconds) + " is out of range");
  }
  *out = static_cast<Ticks>(std::llround(seconds * static_cast<double>(kTicksPerSecond)));
  return Status::Ok();
}

}  // namespace

Result<CallConfig> ResolveOptions(const v1::AnimateOptions& options, const ModelRegistry& registry,
                                  const Limits& limits) {
  CallConfig config;
  auto synth = registry.Find(options.model());
  if (!synth.ok()) return synth.status();
  config.synthesizer = *synth;
  const Model& model = config.synthesizer->model();

  if (options.frames_per_chunk() > limits.max_frames_per_chunk) {
    return InvalidArgumentError(
        "options.frames_per_chunk: " + std::to_string(options.frames_per_chunk()) +
        " is more than the limit of " + std::to_string(limits.max_frames_per_chunk));
  }
  config.frames_per_chunk = options.frames_per_chunk() == 0 ? limits.default_frames_per_chunk
                                                            : options.frames_per_chunk();

  for (int i = 0; i < options.markers_size(); ++i) {
    const std::string& name = options.markers(i);
    int found = -1;
    for (size_t m = 0; m < model.marker_names.size(); ++m) {
      if (model.marker_names[m] == name) found = static_cast<int>(m);
    }
    if (found < 0) {
      return InvalidArgumentError("options.markers[" + std::to_string(i) + "] (" + Quote(name) +
                                  "): unknown marker (model " + Quote(model.name) + " has " +
                                  std::to_string(model.marker_names.size()) +
                                  " markers; GetModelInfo lists them)");
    }
    config.synthesis.markers.push_back(found);
  }

  if (options.has_output_rate()) {
    const FrameRate rate{options.output_rate().num(), options.output_rate().den()};
    if (!rate.valid()) {
      return InvalidArgumentError("options.output_rate: " + std::to_string(rate.num) + "/" +
                                  std::to_string(rate.den) +
                                  " is not a valid rate (num and den must be in 1..1000000)");
    }
    config.synthesis.output_rate = rate;
  }

  switch (options.encoding()) {
    case v1::ENCODING_UNSPECIFIED:
    case v1::ENCODING_FLOAT32:
      config.encoding = v1::ENCODING_FLOAT32;
      break;
    case v1::ENCODING_INT16:
      config.encoding = v1::ENCODING_INT16;
      break;
    default:
      return InvalidArgumentError("options.encoding: unknown value " +
                                  std::to_string(options.encoding()));
  }
  switch (options.pacing()) {
    case v1::PACING_UNSPECIFIED:
    case v1::PACING_AS_FAST_AS_POSSIBLE:
      config.realtime = false;
      break;
    case v1::PACING_REALTIME:
      config.realtime = true;
      break;
    default:
      return InvalidArgumentError("options.pacing: unknown value " +
                                  std::to_string(options.pacing()));
  }
  return config;
}

Status PhoneSpanTicks(const v1::Phone& phone, int64_t index, Ticks* start, Ticks* end) {
  const std::string where = "phones[" + std::to_string(index) + "]";
  switch (phone.span_case()) {
    case v1::Phone::kTicks:
      *start = phone.ticks().start();
      *end = phone.ticks().end();
      return Status::Ok();
    case v1::Phone::kSeconds:
      LIPCART_RETURN_IF_ERROR(
          SecondsToTicks(phone.seconds().start(), where + ".seconds.start", start));
      return SecondsToTicks(phone.seconds().end(), where + ".seconds.end", end);
    default:
      return InvalidArgumentError(where + " (" + Quote(phone.phone()) +
                                  "): missing span (set ticks or seconds)");
  }
}

Status PushPhones(const google::protobuf::RepeatedPtrField<v1::Phone>& phones, const Limits& limits,
                  SynthesisStream* stream) {
  const auto max_end = static_cast<Ticks>(limits.max_duration_seconds * kTicksPerSecond);
  for (const v1::Phone& phone : phones) {
    const int64_t index = stream->phones_pushed();
    if (index >= limits.max_phones) {
      return InvalidArgumentError("phones: more than " + std::to_string(limits.max_phones) +
                                  " phones (the server's limit per request)");
    }
    Ticks start = 0, end = 0;
    LIPCART_RETURN_IF_ERROR(PhoneSpanTicks(phone, index, &start, &end));
    if (end > max_end) {
      return InvalidArgumentError("phones[" + std::to_string(index) + "] (" + Quote(phone.phone()) +
                                  "): end " + FormatSeconds(TicksToSeconds(end)) +
                                  " is beyond the server's limit of " +
                                  FormatSeconds(limits.max_duration_seconds));
    }
    Status pushed = stream->Push(phone.phone(), start, end);
    if (!pushed.ok()) return Status(pushed.code(), ApiPhoneMessage(pushed.message()));
  }
  return Status::Ok();
}

std::string ApiPhoneMessage(const std::string& core_message) {
  static constexpr std::string_view kPrefix = "phone ";
  if (core_message.compare(0, kPrefix.size(), kPrefix) != 0) return core_message;
  size_t digits = kPrefix.size();
  while (digits < core_message.size() &&
         std::isdigit(static_cast<unsigned char>(core_message[digits]))) {
    ++digits;
  }
  if (digits == kPrefix.size()) return core_message;
  return "phones[" + core_message.substr(kPrefix.size(), digits - kPrefix.size()) + "]" +
         core_message.substr(digits);
}

grpc::Status ToGrpcStatus(const Status& status) {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  switch (status.code()) {
    case StatusCode::kOk:
      return grpc::Status::OK;
    case StatusCode::kInvalidArgument:
      code = grpc::StatusCode::INVALID_ARGUMENT;
      break;
    case StatusCode::kNotFound:
      code = grpc::StatusCode::NOT_FOUND;
      break;
    case StatusCode::kFailedPrecondition:
      code = grpc::StatusCode::FAILED_PRECONDITION;
      break;
    case StatusCode::kOutOfRange:
      // Out-of-range input from a caller is still the caller's bad argument.
      code = grpc::StatusCode::INVALID_ARGUMENT;
      break;
    case StatusCode::kDataLoss:
      code = grpc::StatusCode::DATA_LOSS;
      break;
    case StatusCode::kIoError:
      code = grpc::StatusCode::UNAVAILABLE;
      break;
    case StatusCode::kResourceExhausted:
      code = grpc::StatusCode::RESOURCE_EXHAUSTED;
      break;
    case StatusCode::kInternal:
      code = grpc::StatusCode::INTERNAL;
      break;
  }
  return grpc::Status(code, status.message());
}

}  // namespace lipcart::server
