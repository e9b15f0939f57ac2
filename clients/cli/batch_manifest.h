#pragma once
/// @file The episode manifest of `uvd batch` and the shards it is split into.
///
/// A manifest is a text file, one episode per line: `SOURCE<TAB>ID[<TAB>FPS]`, where SOURCE is a
/// video file or a folder of frames (relative paths are relative to the manifest's folder), ID
/// names the episode's outputs ([A-Za-z0-9._-], not starting with '.', unique) and FPS, when
/// given, is the frame rate of a frames folder. Blank lines and lines starting with '#' are
/// skipped.

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "proto_lcm/shard.h"

namespace uvd::cli {

/// One episode of a manifest.
struct ManifestEntry {
  std::string source;         ///< Video file or frames folder (absolute after reading).
  std::string id;             ///< Output id.
  std::optional<double> fps;  ///< Frame rate of a frames folder, if given.
};

/// True if the episode at `position` (0-based, in manifest order) is in `shard`: episode i
/// belongs to shard i mod N.
inline bool owns(const proto::Shard& shard, std::size_t position) {
  return position % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index);
}

/// Parses --shard "I/N" with 0 <= I < N; throws InputError naming --shard and the reason.
proto::Shard parse_batch_shard(const std::string& text);

/// True if `id` is a valid episode id.
bool valid_episode_id(const std::string& id);

/// Reads a manifest; throws InputError naming the file, the line and the reason (bad line,
/// bad id, repeated id, bad fps, no episode at all).
std::vector<ManifestEntry> read_manifest(const std::string& path);

/// Every episode under `root`, in path order: each video file (.mp4 .avi .mkv .mov .webm .m4v)
/// and each folder holding .png/.jpg/.jpeg files. The id is the path below `root` without the
/// extension, folders joined by "__"; a last part named "video" or "frames" (uvd-sim's episode
/// layout, `EPISODE/video.mp4` or `EPISODE/frames/`) is dropped. Throws InputError if `root`
/// is not a folder, holds no episode, or two episodes get the same id.
std::vector<ManifestEntry> scan_episodes(const std::string& root);

/// Writes `entries` as a manifest (absolute sources).
void write_manifest(std::ostream& out, const std::vector<ManifestEntry>& entries);

}  // namespace uvd::cli
