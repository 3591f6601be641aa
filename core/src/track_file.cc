// WriteTrackFile: the extension -> writer table.
#include "lipcart/track_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "lipcart/c3d.h"
#include "lipcart/gltf.h"
#include "lipcart/trc.h"

namespace lipcart {
namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

const std::vector<std::string>& SupportedTrackExtensions() {
  static const std::vector<std::string> kExtensions = {".trc", ".csv",  ".json",
                                                       ".c3d", ".gltf", ".glb"};
  return kExtensions;
}

Status CheckTrackFileExtension(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  const auto& all = SupportedTrackExtensions();
  if (std::find(all.begin(), all.end(), ext) != all.end()) return Status::Ok();
  // Built by appending: GCC 12 reports a false -Wrestrict on "'" + std::string(...).
  std::string message = "'";
  message += path.string();
  message +=
      ext.empty() ? "': no extension" : "': unknown extension '" + path.extension().string() + "'";
  message += "; track files can be";
  for (const auto& e : all) message += " " + e;
  return InvalidArgumentError(message);
}

Status WriteTrackFile(const MarkerTrack& track, const std::filesystem::path& path,
                      const TrackFileOptions& options) {
  LIPCART_RETURN_IF_ERROR(CheckTrackFileExtension(path));
  const std::string ext = LowerExtension(path);
  if (ext == ".trc") return WriteTrcFile(track, path);
  if (ext == ".csv") return WriteMarkerCsvFile(track, path);
  if (ext == ".json") return WriteTrackJsonFile(track, path, options.phones);
  if (ext == ".c3d") return WriteC3dFile(track, path);
  if (ext == ".gltf") return WriteGltfFile(track, path, GltfContainer::kGltf);
  return WriteGltfFile(track, path, GltfContainer::kGlb);
}

}  // namespace lipcart
