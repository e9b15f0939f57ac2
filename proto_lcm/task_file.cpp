/// @file The task file: reading and validation.

#include "proto_lcm/task_file.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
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
  // Read at its size: growing a buffer while reading would take up to twice the file.
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw TaskFileError(fmt::format("{}: cannot read: {}", path, ec.message()));
  if (size > static_cast<std::uintmax_t>(std::numeric_limits<int>::max()))
    throw TaskFileError(fmt::format("{}: {} bytes is beyond the largest task file", path, size));
  std::vector<char> bytes(static_cast<std::size_t>(size));
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())) ||
      in.peek() != std::char_traits<char>::eof())
    throw TaskFileError(fmt::format("{}: changed size while read", path));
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

namespace {

// Reads the big-endian fields of an LCM encoding from a file, checking every length against
// the file's size.
class SummaryReader {
 public:
  SummaryReader(const std::string& path, std::uintmax_t size)
      : path_(path), in_(path, std::ios::binary), size_(size) {
    if (!in_) fail("cannot open");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw TaskFileError(fmt::format("{}: not a uvd.task_t file: {}", path_, why));
  }
  std::uint64_t unsigned_of(int bytes, const char* field) {
    std::uint8_t b[8];
    read(b, bytes, field);
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v = (v << 8) | b[k];
    return v;
  }
  std::int32_t int32(const char* field) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(unsigned_of(4, field)));
  }
  std::string string(const char* field, std::size_t max_length) {
    const std::int32_t length = int32(field);  // with its terminating NUL
    if (length < 1 || static_cast<std::size_t>(length) > max_length + 1)
      fail(fmt::format("{}: length {} is not in 1 .. {}", field, length - 1, max_length));
    std::string text(static_cast<std::size_t>(length), '\0');
    read(reinterpret_cast<std::uint8_t*>(text.data()), length, field);
    if (text.back() != '\0') fail(fmt::format("{}: not terminated", field));
    text.pop_back();
    return text;
  }
  void skip(std::uintmax_t bytes, const char* field) {
    need(bytes, field);
    at_ += bytes;
    in_.seekg(static_cast<std::streamoff>(at_));
  }
  std::vector<std::int32_t> int32s(std::int32_t count, const char* field) {
    need(static_cast<std::uintmax_t>(count) * 4, field);
    std::vector<std::int32_t> out(static_cast<std::size_t>(count));
    for (auto& v : out) v = int32(field);
    return out;
  }
  std::uintmax_t left() const { return size_ - at_; }

 private:
  void need(std::uintmax_t bytes, const char* field) const {
    if (bytes > left())
      fail(fmt::format("{}: {} bytes declared, {} left in the file", field, bytes, left()));
  }
  void read(std::uint8_t* out, int bytes, const char* field) {
    need(static_cast<std::uintmax_t>(bytes), field);
    if (!in_.read(reinterpret_cast<char*>(out), bytes)) fail(fmt::format("{}: cannot read", field));
    at_ += static_cast<std::uintmax_t>(bytes);
  }

  std::string path_;
  std::ifstream in_;
  std::uintmax_t size_;
  std::uintmax_t at_ = 0;
};

}  // namespace

uvd::task_info_t read_task_summary(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw TaskFileError(fmt::format("{}: cannot read: {}", path, ec.message()));
  SummaryReader r(path, size);
  if (static_cast<std::int64_t>(r.unsigned_of(8, "fingerprint")) != uvd::task_t::getHash())
    r.fail("its LCM fingerprint is not uvd.task_t's");
  uvd::task_info_t info{};
  info.created_utime = static_cast<std::int64_t>(r.unsigned_of(8, "created_utime"));
  info.id = r.string("id", kMaxTaskIdLength);
  info.encoder = r.string("encoder", kMaxEncoderFingerprintLength);
  r.skip(4 + 8 + 4 + 1, "min_interval/gamma/window/normalize");
  info.num_frames = r.int32("num_frames");
  info.dim = r.int32("dim");
  if (info.num_frames < 1 || info.dim < 1)
    r.fail(fmt::format("num_frames {} and dim {}: not >= 1", info.num_frames, info.dim));
  const auto frames = static_cast<std::uintmax_t>(info.num_frames);
  r.skip(frames * static_cast<std::uintmax_t>(info.dim) * 4, "embeddings");
  r.skip(frames * (4 + 4), "frame_indices/labels");
  info.num_subgoals = r.int32("num_subgoals");
  if (info.num_subgoals < 1) r.fail("num_subgoals: must be >= 1");
  info.subgoals = r.int32s(info.num_subgoals, "subgoals");
  info.budgets = r.int32s(info.num_subgoals, "budgets");
  // Each thumbnail takes at least its 17-byte header, and num_missing follows.
  if (r.left() < static_cast<std::uintmax_t>(info.num_subgoals) * 17 + 4)
    r.fail("thumbnails: the file ends before them");
  try {
    if (auto problem = task_id_problem(info.id)) throw std::invalid_argument("id: " + *problem);
    require(!info.encoder.empty(), "encoder: is empty");
    if (auto problem = printable_text_problem(info.encoder, kMaxEncoderFingerprintLength))
      throw std::invalid_argument("encoder: " + *problem);
    for (int k = 0; k < info.num_subgoals; ++k) {
      require(
          info.subgoals[k] >= 0 && info.subgoals[k] < info.num_frames,
          fmt::format("subgoals[{}]: {} is outside [0, {})", k, info.subgoals[k], info.num_frames));
      require(k == 0 || info.subgoals[k] > info.subgoals[k - 1],
              fmt::format("subgoals[{}]: not increasing", k));
    }
  } catch (const std::invalid_argument& e) {
    throw TaskFileError(fmt::format("{}: {}", path, e.what()));
  }
  return info;
}

}  // namespace uvd::proto
