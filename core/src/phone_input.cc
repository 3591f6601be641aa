// Picks a phone reader by extension and applies the phone map: the one path `lipcart synth`
// and `lipcart-client animate` share.
#include "lipcart/phone_input.h"

#include <cctype>

#include "lipcart/phone_map.h"

namespace lipcart {

PhoneFileFormat PhoneFileFormatFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".textgrid") return PhoneFileFormat::kTextGrid;
  if (ext == ".pho") return PhoneFileFormat::kPho;
  if (ext == ".json") return PhoneFileFormat::kJson;
  if (ext == ".marks" || ext == ".jsonl") return PhoneFileFormat::kSpeechMarks;
  return PhoneFileFormat::kHtk;
}

Result<std::vector<LabelSegment>> ReadPhoneInput(const std::filesystem::path& path,
                                                 const PhoneInputOptions& options) {
  // The map first, so a misspelt --phone-map fails before the file is read.
  LIPCART_ASSIGN_OR_RETURN(const std::optional<PhoneMap> map, LoadPhoneMap(options.phone_map));
  LIPCART_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  const std::string source = path.string();
  Result<std::vector<LabelSegment>> segments = InvalidArgumentError("unreachable");
  switch (PhoneFileFormatFor(path)) {
    case PhoneFileFormat::kHtk:
      segments = ParseHtkLabels(text, source);
      break;
    case PhoneFileFormat::kTextGrid:
      segments = ParseTextGrid(text, source);
      break;
    case PhoneFileFormat::kPho:
      segments = ParsePho(text, source);
      break;
    case PhoneFileFormat::kJson:
      segments = ParsePhoneJson(text, source);
      break;
    case PhoneFileFormat::kSpeechMarks:
      segments = ParseSpeechMarks(text, source, options.speech_marks);
      break;
  }
  if (!segments.ok() || !map) return segments;
  return map->Apply(*segments, source);
}

}  // namespace lipcart
