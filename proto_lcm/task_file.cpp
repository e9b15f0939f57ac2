/// @file The task file: reading and validation.

#include "proto_lcm/task_file.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "proto_lcm/ids.h"
#include "proto_lcm/wire_check.h"

namespace uvd::proto {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

std::string default_data_dir() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && xdg[0] == '/') return std::string(xdg) + "/uvd";
  const char* home = std::getenv("HOME");
  if (home != nullptr && home[0] != '\0') return std::string(home) + "/.local/share/uvd";
  return "uvd-data";
}

void validate_task(const uvd::task_t& r) {
  if (auto problem = task_id_problem(r.id)) throw std::invalid_argument("id: " + *problem);
  require(!r.encoder.empty(), "encoder: is empty");
  // Printed and put in JSON by every reader (uvd tasks list, export): text, never raw bytes.
  if (auto problem = printable_text_problem(r.encoder, kMaxEncoderFingerprintLength))
    throw std::invalid_argument("encoder: " + *problem);
  require(r.num_frames >= 1, fmt::format("num_frames: {} is not >= 1", r.num_frames));
  require(r.dim >= 1, fmt::format("dim: {} is not >= 1", r.dim));
  require(static_cast<int>(r.embeddings.size()) == r.num_frames,
          "embeddings: row count differs from num_frames");
  for (const auto& row : r.embeddings)
    require(static_cast<int>(row.size()) == r.dim, "embeddings: a row's length differs from dim");
  require(static_cast<int>(r.frame_indices.size()) == r.num_frames,
          "frame_indices: length differs from num_frames");
  require(static_cast<int>(r.labels.size()) == r.num_frames,
          "labels: length differs from num_frames");
  require(r.num_subgoals >= 1, "num_subgoals: must be >= 1");
  require(static_cast<int>(r.subgoals.size()) == r.num_subgoals &&
              static_cast<int>(r.budgets.size()) == r.num_subgoals &&
              static_cast<int>(r.thumbnails.size()) == r.num_subgoals,
          "subgoals/budgets/thumbnails: lengths differ from num_subgoals");
  for (int k = 0; k < r.num_subgoals; ++k) {
    require(r.thumbnails[k].size == static_cast<int>(r.thumbnails[k].data.size()),
            fmt::format("thumbnails[{}]: size differs from the number of data bytes", k));
    require(r.subgoals[k] >= 0 && r.subgoals[k] < r.num_frames,
            fmt::format("subgoals[{}]: {} is outside [0, {})", k, r.subgoals[k], r.num_frames));
    require(k == 0 || r.subgoals[k] > r.subgoals[k - 1],
            fmt::format("subgoals[{}]: not increasing", k));
  }
  for (int t = 0; t < r.num_frames; ++t)
    require(r.labels[t] >= 0 && r.labels[t] < r.num_subgoals,
            fmt::format("labels[{}]: {} is outside [0, {})", t, r.labels[t], r.num_subgoals));
  require(static_cast<int>(r.missing_frames.size()) == r.num_missing,
          "missing_frames: length differs from num_missing");
}

uvd::task_t read_task_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TaskFileError(fmt::format("{}: cannot open", path));
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  // decode() allocates what the counts declare and trusts string lengths: check them first.
  if (const WireProblem problem =
          task_wire_problem(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()))
    throw TaskFileError(fmt::format("{}: not a uvd.task_t file: {}", path, *problem));
  uvd::task_t record{};
  if (record.decode(bytes.data(), 0, static_cast<int>(bytes.size())) !=
      static_cast<int>(bytes.size()))
    throw TaskFileError(fmt::format("{}: not a uvd.task_t file (corrupt or truncated)", path));
  try {
    validate_task(record);
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(fmt::format("{}: {}", path, e.what()));
  }
  return record;
}

}  // namespace uvd::proto
