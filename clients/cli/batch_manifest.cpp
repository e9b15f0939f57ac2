/// @file Reading, writing and making `uvd batch` manifests.

#include "clients/cli/batch_manifest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "clients/cli/commands.h"

namespace uvd::cli {
namespace {

namespace fs = std::filesystem;

bool has_extension(const fs::path& path, std::initializer_list<const char*> extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::any_of(extensions.begin(), extensions.end(), [&](const char* e) { return ext == e; });
}

bool is_video(const fs::path& path) {
  return has_extension(path, {".mp4", ".avi", ".mkv", ".mov", ".webm", ".m4v"});
}

bool holds_frames(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && has_extension(entry.path(), {".png", ".jpg", ".jpeg"}))
      return true;
  return false;
}

// The id of an episode at `relative` (below the scanned root), "" if none is left.
std::string episode_id(fs::path relative, bool video) {
  if (relative == ".") return "";
  if (video) relative.replace_extension();
  const std::string last = relative.filename().string();
  if ((video && last == "video") || (!video && last == "frames")) relative = relative.parent_path();
  std::string id;
  for (const auto& part : relative) {
    std::string clean = part.string();
    for (char& c : clean)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
    id += (id.empty() ? "" : "__") + clean;
  }
  while (!id.empty() && id.front() == '.') id.front() = '_';
  return id;
}

}  // namespace

proto::Shard parse_batch_shard(const std::string& text) {
  try {
    return proto::parse_shard(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--shard: ") + e.what());
  }
}

bool valid_episode_id(const std::string& id) {
  return !id.empty() && id.size() <= 200 && id.front() != '.' &&
         std::all_of(id.begin(), id.end(), [](unsigned char c) {
           return std::isalnum(c) || c == '.' || c == '_' || c == '-';
         });
}

std::vector<ManifestEntry> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("--manifest {}: cannot open", path));
  const fs::path base = fs::absolute(path).parent_path();
  std::vector<ManifestEntry> entries;
  std::set<std::string> ids;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto fail = [&](const std::string& reason) {
      throw InputError(fmt::format("--manifest {} line {}: {}", path, number, reason));
    };
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> fields;
    std::istringstream split(line);
    for (std::string field; std::getline(split, field, '\t');) fields.push_back(field);
    if (fields.size() < 2 || fields.size() > 3)
      fail(fmt::format("expected SOURCE<TAB>ID[<TAB>FPS], got {} tab-separated fields",
                       fields.size()));
    ManifestEntry entry;
    if (fields[0].empty()) fail("SOURCE is empty");
    entry.source = (base / fields[0]).lexically_normal().string();
    entry.id = fields[1];
    if (!valid_episode_id(entry.id))
      fail(
          fmt::format("ID '{}': use letters, digits, '.', '_' and '-' (not first '.'), at most "
                      "200",
                      entry.id));
    if (!ids.insert(entry.id).second) fail(fmt::format("ID '{}' appears twice", entry.id));
    if (fields.size() == 3 && !fields[2].empty()) {
      char* end = nullptr;
      const double fps = std::strtod(fields[2].c_str(), &end);
      if (end == fields[2].c_str() || *end != '\0' || !std::isfinite(fps) || fps <= 0)
        fail(fmt::format("FPS '{}' is not a positive number", fields[2]));
      entry.fps = fps;
    }
    entries.push_back(std::move(entry));
  }
  if (entries.empty()) throw InputError(fmt::format("--manifest {}: no episode", path));
  return entries;
}

std::vector<ManifestEntry> scan_episodes(const std::string& root) {
  if (!fs::is_directory(root)) throw InputError(fmt::format("DIR {}: not a folder", root));
  const fs::path base = fs::absolute(root).lexically_normal();
  std::vector<fs::path> paths;
  for (auto it = fs::recursive_directory_iterator(base); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_regular_file() && is_video(it->path())) paths.push_back(it->path());
    if (it->is_directory() && holds_frames(it->path())) paths.push_back(it->path());
  }
  if (fs::is_directory(base) && holds_frames(base)) paths.push_back(base);
  std::sort(paths.begin(), paths.end());
  std::vector<ManifestEntry> entries;
  std::map<std::string, std::string> by_id;
  for (const fs::path& path : paths) {
    const bool video = fs::is_regular_file(path);
    std::string id = episode_id(path.lexically_relative(base), video);
    if (id.empty()) id = episode_id(base.filename(), false);
    if (const auto [it, fresh] = by_id.emplace(id, path.string()); !fresh)
      throw InputError(fmt::format("DIR {}: {} and {} both make episode id '{}'", root, it->second,
                                   path.string(), id));
    entries.push_back({path.string(), id, std::nullopt});
  }
  if (entries.empty())
    throw InputError(fmt::format("DIR {}: no video file and no folder of frames", root));
  return entries;
}

void write_manifest(std::ostream& out, const std::vector<ManifestEntry>& entries) {
  out << "# uvd batch manifest: SOURCE<TAB>ID[<TAB>FPS]\n";
  for (const ManifestEntry& e : entries) {
    out << e.source << '\t' << e.id;
    if (e.fps) out << '\t' << *e.fps;
    out << '\n';
  }
}

}  // namespace uvd::cli
