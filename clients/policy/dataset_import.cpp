#include "clients/policy/dataset_import.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "clients/policy/dataset_check.h"
#include "clients/policy/dataset_folder.h"
#include "daemon/encode/frame_source.h"
#include "sim/episode_folder.h"

namespace uvd::policy {
namespace fs = std::filesystem;
namespace key = sim::episode_folder;
namespace files = dataset_files;

namespace {

// What `uvd batch run` wrote beside each episode's outputs.
constexpr const char* kRecord = "record.json";

std::optional<nlohmann::json> read_json(const fs::path& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open";
    return std::nullopt;
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    error = fmt::format("not valid JSON ({})", e.what());
    return std::nullopt;
  }
}

// The sorted names of the subfolders of `dir` that do not start with '.'.
std::vector<std::string> subfolders(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.front() != '.') names.push_back(name);
  }
  std::sort(names.begin(), names.end(), encode::natural_less);
  return names;
}

// Copies `from` to `to` if it exists; a problem (episode `id`, file `name`) if it is required
// and missing.
void copy_if_there(const fs::path& from, const fs::path& to, bool required, const std::string& id,
                   const std::string& where, std::vector<DatasetProblem>& problems) {
  if (!fs::exists(from)) {
    if (required) problems.push_back({id, from.filename().string(), "missing in " + where});
    return;
  }
  fs::copy_file(from, to);
}

// Assembles episode `id` into `dir` from the batch's `batch_dir` and the user's `user_dir`;
// false (and problems) if it cannot.
bool import_episode(const std::string& id, const fs::path& batch_dir, const fs::path& user_dir,
                    const fs::path& dir, std::vector<DatasetProblem>& problems) {
  const std::string in_batch = "--batch " + batch_dir.string();
  const std::string in_actions = "--actions " + user_dir.string();
  std::string error;
  if (!fs::is_directory(batch_dir)) {
    problems.push_back({id, "", "no such episode in --batch " + batch_dir.parent_path().string()});
    return false;
  }
  const auto record = read_json(batch_dir / kRecord, error);
  if (!record) {
    problems.push_back({id, kRecord, error + " in " + in_batch});
    return false;
  }
  if (record->value("status", "") != "ok") {
    problems.push_back(
        {id, kRecord,
         fmt::format("uvd batch run failed this episode ({}); rerun it (a rerun retries failed "
                     "episodes) or remove {}",
                     record->value("reason", "no reason given"), user_dir.string())});
    return false;
  }
  fs::create_directories(dir);
  const std::size_t before = problems.size();
  copy_if_there(batch_dir / files::kEmbeddings, dir / files::kEmbeddings, true, id, in_batch,
                problems);
  copy_if_there(batch_dir / files::kEmbeddingsMeta, dir / files::kEmbeddingsMeta, true, id,
                in_batch, problems);
  copy_if_there(user_dir / key::kActions, dir / key::kActions, true, id, in_actions, problems);
  copy_if_there(user_dir / key::kProprio, dir / key::kProprio, true, id, in_actions, problems);
  copy_if_there(user_dir / key::kObjectState, dir / key::kObjectState, false, id, in_actions,
                problems);
  // meta.json: the user's, plus where the frames came from and their rate.
  nlohmann::json meta = nlohmann::json::object();
  if (fs::exists(user_dir / key::kMeta)) {
    const auto user = read_json(user_dir / key::kMeta, error);
    if (!user || !user->is_object()) {
      problems.push_back({id, key::kMeta,
                          (user ? std::string("not a JSON object") : error) + " in " + in_actions});
      return false;
    }
    meta = *user;
  }
  meta["source"] = record->value("source", "");
  meta["batch_episode"] = batch_dir.string();
  if (!meta.contains(files::kFps)) {
    const auto embedded = read_json(batch_dir / files::kEmbeddingsMeta, error);
    if (embedded && embedded->is_object() && embedded->contains("fps") &&
        (*embedded)["fps"].is_number())
      meta[files::kFps] = (*embedded)["fps"];
  }
  std::ofstream meta_file(dir / key::kMeta);
  meta_file << meta.dump(2) << "\n";
  if (!meta_file) throw std::runtime_error((dir / key::kMeta).string() + ": cannot write");
  return problems.size() == before;
}

}  // namespace

ImportResult import_batch(const ImportOptions& options) {
  if (options.batch.empty()) throw std::invalid_argument("--batch: required");
  if (options.actions.empty()) throw std::invalid_argument("--actions: required");
  if (options.out.empty()) throw std::invalid_argument("--out: required");
  const fs::path episodes = fs::path(options.batch) / "episodes";
  if (!fs::is_directory(episodes)) {
    throw std::invalid_argument("--batch: " + options.batch +
                                ": no episodes/ folder (the --out of `uvd batch run`)");
  }
  if (!fs::is_directory(options.actions))
    throw std::invalid_argument("--actions: " + options.actions + ": not a folder");
  fs::path out = fs::path(options.out).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // "DATASET/"
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    throw std::invalid_argument("--out: " + options.out +
                                " exists and is not empty; give a new folder");
  }

  ImportResult result;
  std::vector<DatasetProblem> problems;
  const std::vector<std::string> ids = subfolders(options.actions);
  if (ids.empty()) {
    throw std::invalid_argument("--actions: " + options.actions +
                                ": no ID/ folders (one per batch episode, with actions.npy and "
                                "proprio.npy)");
  }
  for (const std::string& id : subfolders(episodes)) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) result.unused.push_back(id);
  }

  // Assembled aside, renamed into place when clean.
  const fs::path partial =
      out.parent_path() / fmt::format(".{}.partial-{}", out.filename().string(), ::getpid());
  fs::remove_all(partial);
  fs::create_directories(partial);
  try {
    int written = 0;
    for (const std::string& id : ids) {
      const std::size_t before = problems.size();
      if (import_episode(id, episodes / id, fs::path(options.actions) / id, partial / id,
                         problems)) {
        ++written;
      }
      // An episode with a problem here is left out of the check below (which would name its
      // missing files a second time).
      if (problems.size() > before) fs::remove_all(partial / id);
    }
    if (written > 0) {
      const DatasetReport report = check_dataset(partial.string());
      problems.insert(problems.end(), report.problems.begin(), report.problems.end());
      result.episodes = report.episodes;
      result.frames = report.frames;
      if (!report.embeddings.empty()) result.encoder = report.embeddings.begin()->first;
    }
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
  if (!problems.empty()) {
    fs::remove_all(partial);
    std::string text = fmt::format("import: {} problem{}, nothing written:", problems.size(),
                                   problems.size() == 1 ? "" : "s");
    for (const DatasetProblem& p : problems) text += "\n  " + p.text();
    throw std::invalid_argument(text);
  }
  if (fs::exists(out)) fs::remove(out);  // empty
  fs::rename(partial, out);
  return result;
}

}  // namespace uvd::policy
