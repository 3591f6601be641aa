// Festival through its command-line interpreter: a generated Scheme script in a temporary
// directory prints the Segment relation and saves the wave.
#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include "lipcart/labels.h"
#include "lipcart/tts/subprocess.h"
#include "lipcart/tts/tts.h"
#include "lipcart/tts/wav.h"

namespace lipcart::tts {
namespace {

constexpr std::string_view kSegmentTag = "LIPCART-SEG";

// A Scheme string literal: backslashes and quotes escaped; control characters become spaces
// (Festival reads text, not markup).
std::string SchemeString(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') out.push_back('\\');
    out.push_back(static_cast<unsigned char>(c) < 0x20 ? ' ' : c);
  }
  return out + "\"";
}

bool IsVoiceName(std::string_view v) {
  if (v.empty()) return false;
  for (char c : v) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  }
  return true;
}

// Removes the directory on every path out of SynthesizeFestival.
struct TempDir {
  std::filesystem::path path;
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) std::filesystem::remove_all(path, ec);
  }
};

Result<std::filesystem::path> MakeTempDir(const std::string& parent_option) {
  std::string parent = parent_option;
  if (parent.empty()) {
    const char* t = std::getenv("TMPDIR");
    parent = t != nullptr && *t != '\0' ? t : "/tmp";
  }
  std::string templ = (std::filesystem::path(parent) / "lipcart-festival-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    return IoError("festival: cannot make a temporary directory in " + parent + ": " +
                   std::strerror(errno));
  }
  return std::filesystem::path(templ);
}

}  // namespace

Result<TtsResult> SynthesizeFestival(std::string_view text, const FestivalOptions& options) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return InvalidArgumentError("festival: the text is empty");
  }
  if (!IsVoiceName(options.voice)) {
    return InvalidArgumentError("festival: voice '" + options.voice +
                                "' is not a voice name (letters, digits, _ and -)");
  }
  auto dir = MakeTempDir(options.temp_parent);
  if (!dir.ok()) return dir.status();
  TempDir cleanup{*dir};
  const std::filesystem::path wav = *dir / "festival.wav";
  const std::filesystem::path script = *dir / "say.scm";

  std::ostringstream scm;
  scm << "(voice_" << options.voice << ")\n"
      << "(set! utt (Utterance Text " << SchemeString(text) << "))\n"
      << "(utt.synth utt)\n"
      << "(mapcar (lambda (s) (format t \"" << kSegmentTag
      << " %s %f\\n\" (item.name s) (item.feat s 'end)))\n"
      << "        (utt.relation.items utt 'Segment))\n"
      << "(utt.save.wave utt " << SchemeString(wav.string()) << " 'riff)\n";
  LIPCART_RETURN_IF_ERROR(WriteTextFile(script, scm.str()));

  auto run = RunProcess({options.executable, "--batch", script.string()}, "", options.timeout_s);
  if (!run.ok()) {
    return NotFoundError("festival: " + run.status().message() +
                         " (install festival and festvox-kallpc16k, or pass its path)");
  }
  const ProcessOutput& out = *run;
  if (out.timed_out) {
    return InternalError("festival: '" + options.executable + "' did not finish in " +
                         std::to_string(options.timeout_s) + " s");
  }
  if (out.exit_code != 0) {
    return InternalError("festival: '" + options.executable + "' exited with " +
                         (out.term_signal ? "signal " + std::to_string(out.term_signal)
                                          : "status " + std::to_string(out.exit_code)) +
                         "; stderr: " + out.StderrTail());
  }

  // Festival prints errors on stdout and still exits 0 in --batch mode, so the output is
  // checked for the segment lines and the wave for existence.
  std::istringstream lines(out.stdout_text);
  std::string line;
  std::vector<TimedSymbol> phones;
  Ticks previous_end = 0;
  int line_no = 0;
  while (std::getline(lines, line)) {
    ++line_no;
    std::istringstream fields(line);
    std::string tag, name;
    double end_s = 0.0;
    if (!(fields >> tag) || tag != kSegmentTag) continue;
    if (!(fields >> name >> end_s) || !std::isfinite(end_s) || end_s < 0 || end_s > 3600.0) {
      return InternalError("festival: output line " + std::to_string(line_no) +
                           " is not 'segment end_seconds': " + line);
    }
    const Ticks end = std::llround(end_s * kTicksPerSecond);
    if (end < previous_end) {
      return InternalError("festival: segment " + std::to_string(phones.size() + 1) + " ('" + name +
                           "') ends before the previous one");
    }
    if (end > previous_end) phones.push_back({name, previous_end, end});
    previous_end = end;
  }
  if (phones.empty()) {
    return InternalError(
        "festival: no segments in its output (is the voice '" + options.voice +
        "' installed?); output: " + ProcessOutput{0, 0, false, "", out.stdout_text}.StderrTail() +
        " stderr: " + out.StderrTail());
  }
  auto audio = ReadWavFile(wav);
  if (!audio.ok()) return audio.status().WithContext("festival: reading its wave");
  TtsResult result;
  result.engine = "festival";
  result.sample_rate_hz = audio->sample_rate_hz;
  result.samples = std::move(audio->samples);
  result.phones = std::move(phones);
  LIPCART_RETURN_IF_ERROR(FitPhonesToAudio(result.AudioTicks(), &result.phones));
  return result;
}

}  // namespace lipcart::tts
