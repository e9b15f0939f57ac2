/// @file `uvd stream`: publishes a video or a frames folder to uvdd as a demo or a live stream.

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <variant>
#include <vector>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/cli/frame_input.h"
#include "clients/cli/subgoal_method.h"
#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/core/embeddings.h"
#include "daemon/io/npy.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/modes.h"

namespace uvd::cli {
namespace {

struct StreamOptions {
  std::string video;
  std::string frames;
  std::string embeddings;
  std::string encoder_fingerprint;
  std::string stream;
  std::string demo;
  std::string live;
  std::string episode = "live";
  double fps = 0;
  std::string encoding = "jpeg";
  std::string goal_mode = proto::kDefaultModeName;
  std::string reward_mode = proto::kDefaultModeName;
  bool wait = false;
  std::string json_path;
  BusOptions bus;
};

// Error codes of a command (SET_TASK, BEGIN_DEMO) after which the run cannot produce anything:
// sending the rest of the video would be pointless.
const std::set<proto::ErrorCode> kLiveFatalCodes = {
    proto::ErrorCode::kUnknownTask,    proto::ErrorCode::kEncoderMismatch,
    proto::ErrorCode::kBadField,       proto::ErrorCode::kBadStream,
    proto::ErrorCode::kTooManyStreams, proto::ErrorCode::kStreamNotAllowed};
const std::set<proto::ErrorCode> kDemoFatalCodes = {
    proto::ErrorCode::kTaskExists,     proto::ErrorCode::kBadTaskId,
    proto::ErrorCode::kDemoActive,     proto::ErrorCode::kBadStream,
    proto::ErrorCode::kTooManyStreams, proto::ErrorCode::kStreamNotAllowed};

bool ends_run(const uvd::error_t& e, bool demo) {
  const auto code = proto::error_code_from_wire(e.code);
  return code && (demo ? kDemoFatalCodes : kLiveFatalCodes).count(*code) != 0;
}

class JsonOut {
 public:
  explicit JsonOut(const std::string& path) {
    if (path.empty() || path == "-") return;
    file_.open(path);
    if (!file_) throw InputError("--json: cannot open '" + path + "' for writing");
  }
  std::ostream& stream() { return file_.is_open() ? file_ : std::cout; }

 private:
  std::ofstream file_;
};

nlohmann::json goal_json(const uvd::goal_t& g) {
  return {{"stream", g.stream},
          {"episode", g.episode},
          {"frame", g.frame_index},
          {"task_id", g.task_id},
          {"goal_index", g.goal_index},
          {"next_goal_index", g.next_goal_index},
          {"num_goals", g.num_goals},
          {"goal_frame", g.goal_frame},
          {"next_goal_frame", g.next_goal_frame},
          {"steps_on_goal", g.steps_on_goal},
          {"distance", g.distance},
          {"normalized_distance", g.normalized_distance},
          {"switched", g.switched != 0},
          {"forced", g.forced != 0},
          {"done", g.done != 0},
          {"nearest_frame", g.nearest_frame},
          {"reward",
           {{"progress", g.reward.progress},
            {"subgoal_bonus", g.reward.subgoal_bonus},
            {"final_bonus", g.reward.final_bonus},
            {"total", g.reward.total},
            {"normalized_distance", g.reward.normalized_distance},
            {"final_normalized_distance", g.reward.final_normalized_distance}}},
          {"latency_ms", static_cast<double>(bus::now_utime() - g.frame_utime) / 1000.0}};
}

nlohmann::json subgoals_json(const uvd::subgoals_t& s, double fps, double stream_ms) {
  DecomposeParams params;
  params.min_interval = s.min_interval;
  params.gamma = s.gamma;
  if (s.window > 0) params.window = s.window;
  params.normalize = s.normalize;
  nlohmann::json json =
      decomposition_json(s.subgoals, s.num_frames, s.dim, params, parse_subgoal_method("uvd"));
  json["task_id"] = s.episode;
  json["stream"] = s.stream;
  json["stored"] = s.stored != 0;
  json["encoder"] = {{"fingerprint", s.encoder}, {"dim", s.dim}};
  json["fps"] = fps;
  json["subgoal_frames"] = s.subgoal_frames;
  json["missing_frames"] = s.missing_frames;
  json["num_dropped"] = s.num_dropped;
  json["timing_ms"] = {{"decompose", s.decompose_ms}, {"stream", stream_ms}};
  return json;
}

// Embeddings to send instead of frames (--embeddings), with the encoder that made them.
struct EmbeddingsInput {
  Embeddings rows;
  std::string fingerprint;
  std::string name;
  std::optional<double> fps;
};

EmbeddingsInput load_embeddings(const StreamOptions& o) {
  EmbeddingsInput in;
  try {
    in.rows = std::visit([](const auto& m) { return Embeddings(m.template cast<float>()); },
                         io::read_embeddings_npy(o.embeddings));
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--embeddings: ") + e.what());
  }
  // uvd embed (and decompose --save-embeddings) write which encoder made them beside them.
  const EmbeddingsMeta meta = read_embeddings_meta("--embeddings", o.embeddings);
  if (meta.encoder.is_object()) {
    in.fingerprint = meta.encoder.value("fingerprint", "");
    in.name = meta.encoder.value("name", "");
  }
  if (meta.fps.is_number()) in.fps = meta.fps.get<double>();
  if (!o.encoder_fingerprint.empty()) in.fingerprint = o.encoder_fingerprint;
  if (in.fingerprint.empty())
    throw InputError(
        "--embeddings: no encoder fingerprint: give --encoder-fingerprint, or keep "
        "the .encoder.json uvd embed wrote beside the .npy");
  return in;
}

void run(const StreamOptions& o) {
  if (!o.video.empty() + !o.frames.empty() + !o.embeddings.empty() != 1)
    throw InputError("give exactly one of --video FILE, --frames DIR or --embeddings FILE.npy");
  std::unique_ptr<encode::FrameSource> source;
  std::optional<EmbeddingsInput> given;
  if (o.embeddings.empty()) {
    FrameInputOptions input;
    input.video = o.video;
    input.frames = o.frames;
    source = open_frame_input(input);
  } else {
    given = load_embeddings(o);
  }
  const double fps = o.fps > 0 ? o.fps : (source ? source->fps() : given->fps).value_or(30.0);
  const auto encoding = static_cast<client::Encoding>(proto::encoding_from_name(o.encoding));
  const bool demo = !o.demo.empty();
  const std::string episode = demo ? o.demo : o.episode;
  auto client = connect(o.bus);
  JsonOut out(o.json_path);
  if (demo) {
    // Nothing answers a demo before its end: without uvdd the whole video would go into the
    // void. Its heartbeat (once a second) shows it is there.
    try {
      client->wait_status(timeout_of(o.bus));
    } catch (const client::ClientError&) {
      throw InputError(fmt::format(
          "no heartbeat from uvdd within {} ms (is it running with --prefix {} on this LCM "
          "URL?); no frame was sent",
          timeout_of(o.bus).count(), o.bus.client.prefix));
    }
  }

  // Live: print each goal as it arrives; stop on an error that makes the run pointless.
  int answered = 0;
  int sent = 0;
  std::optional<uvd::error_t> fatal;
  // A demo: why uvdd could not store its task (storage failed, or too many frames missing).
  std::optional<uvd::error_t> storage_failed;
  std::optional<uvd::error_t> incomplete;
  // uvdd does not confirm BEGIN_DEMO: when a frame sent after the latest one is refused with
  // no_demo, it was lost: send it again before the next frame (frames sent before it are refused
  // as expected, so each loss costs one repeat). SET_TASK is confirmed, but a live frame refused
  // with no_task after it (uvdd restarted, or another sender's SET_TASK was refused) gets it
  // sent again the same way.
  const std::string_view lost_start_code =
      proto::wire_name(demo ? proto::ErrorCode::kNoDemo : proto::ErrorCode::kNoTask);
  int started_at = 0;  // frames sent before the latest BEGIN_DEMO / SET_TASK
  bool start_lost = false;
  client->on_error([&](const uvd::error_t& e) {
    if (e.stream != o.stream) return;
    if (demo && e.episode == episode && e.frame_index < 0) {
      if (e.code == proto::wire_name(proto::ErrorCode::kStorageFailed)) storage_failed = e;
      if (e.code == proto::wire_name(proto::ErrorCode::kDemoIncomplete)) incomplete = e;
    }
    if (e.episode == episode && e.frame_index >= started_at && e.code == lost_start_code)
      start_lost = true;
    if (!demo && e.episode == episode && e.frame_index >= 0) ++answered;
    // A demo's frames refused for what refused its BEGIN_DEMO (task_exists, bad_task_id) end
    // the run with that one error, not a line per frame.
    const bool refuses_demo = demo && e.episode == episode && ends_run(e, demo);
    if (e.frame_index >= 0 && !refuses_demo &&
        !(demo && e.code == proto::wire_name(proto::ErrorCode::kDemoGap)))
      std::cerr << "uvd: uvdd rejected frame " << e.frame_index << ": " << e.code << ": " << e.text
                << "\n";
    if (refuses_demo || (!demo && e.frame_index < 0 && ends_run(e, demo))) {
      if (!fatal) fatal = e;
    }
    // Live frames of another encoder than the task's: every later one would be refused too.
    if (!demo && e.code == proto::wire_name(proto::ErrorCode::kEncoderMismatch)) fatal = e;
  });
  // Live: any goal or error for this stream shows that uvdd is there.
  const auto no_daemon = [&] {
    return InputError(fmt::format(
        "no answer from uvdd within {} ms of the first frame (is it running with --prefix {} on "
        "this LCM URL?)",
        timeout_of(o.bus).count(), o.bus.client.prefix));
  };
  const auto start_run = [&] {
    if (demo) {
      client->begin_demo(o.stream, episode);
    } else {
      // Confirmed before any frame goes out: no goal of another task is ever printed.
      try {
        client->follow_task(
            o.stream, o.live,
            static_cast<client::GoalMode>(proto::goal_mode_from_name(o.goal_mode)),
            static_cast<client::RewardMode>(proto::reward_mode_from_name(o.reward_mode)),
            timeout_of(o.bus), resend_every_of(o.bus));
      } catch (const client::ClientError& e) {
        if (e.error)
          throw InputError("uvdd refused the stream: " + e.error->code + ": " + e.error->text);
        throw InputError(fmt::format(
            "no answer from uvdd within {} ms to SET_TASK (is it running with --prefix {} on "
            "this LCM URL?)",
            timeout_of(o.bus).count(), o.bus.client.prefix));
      }
    }
    started_at = sent;
    start_lost = false;
  };
  if (!demo) {
    client->on_goal([&](const uvd::goal_t& g) {
      if (g.stream != o.stream || g.episode != episode) return;
      ++answered;
      out.stream() << goal_json(g).dump() << "\n" << std::flush;
    });
  }
  start_run();

  const auto period = std::chrono::duration<double>(1.0 / fps);
  const auto start = std::chrono::steady_clock::now();
  // The next frame or embedding as a send; false at the end.
  const auto send_next = [&]() -> bool {
    const client::Role role = demo ? client::Role::kDemo : client::Role::kLive;
    if (given) {
      if (sent >= given->rows.rows()) return false;
      const Embedding row = given->rows.row(sent).transpose();
      client->send_embedding(o.stream, episode, sent, role, given->fingerprint,
                             std::vector<float>(row.data(), row.data() + row.size()), given->name);
      return true;
    }
    auto frame = source->next();
    if (!frame) return false;
    client->send_frame(o.stream, episode, sent, role, frame->rgb, encoding);
    return true;
  };
  try {
    for (;;) {
      const auto due =
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * sent);
      for (auto now = std::chrono::steady_clock::now(); now < due;
           now = std::chrono::steady_clock::now()) {
        client->handle(static_cast<int>(
            std::chrono::duration_cast<std::chrono::milliseconds>(due - now).count()));
      }
      if (fatal) throw InputError("uvdd refused the stream: " + fatal->code + ": " + fatal->text);
      if (!demo && answered == 0 && sent > 0 &&
          std::chrono::steady_clock::now() - start > timeout_of(o.bus))
        throw no_daemon();
      if (start_lost) {
        std::cerr << "uvd: " << (demo ? "BEGIN_DEMO" : "SET_TASK")
                  << " was lost (a later frame got " << lost_start_code << "); sending it again\n";
        start_run();
      }
      if (!send_next()) break;
      ++sent;
      client->handle(0);
    }
  } catch (const proto::DecodeError& e) {
    throw InputError(std::string(o.video.empty() ? "--frames: " : "--video: ") + e.what());
  }
  const double stream_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  try {
    if (demo) {
      if (!o.wait) {
        // Unconfirmed: if it is lost, uvdd closes the demo after its --demo-idle-timeout.
        client->end_demo(o.stream, episode, sent);
        return;
      }
      const uvd::subgoals_t s = client->finish_demo(o.stream, episode, sent, timeout_of(o.bus));
      out.stream() << subgoals_json(s, fps, stream_ms).dump(2) << "\n";
      const std::optional<uvd::error_t>& why = storage_failed ? storage_failed : incomplete;
      if (!s.stored)
        throw InputError("uvdd decomposed the demo but could not store the task" +
                         (why ? ": " + why->text : std::string()));
      return;
    }
    // Live: wait for the answers still in flight.
    const auto deadline = std::chrono::steady_clock::now() + timeout_of(o.bus);
    while (answered < sent && !fatal && std::chrono::steady_clock::now() < deadline)
      client->handle(50);
    if (fatal) throw InputError("uvdd refused the stream: " + fatal->code + ": " + fatal->text);
    if (answered == 0 && sent > 0) throw no_daemon();
    if (answered < sent)
      std::cerr << "uvd: " << sent - answered << " of " << sent
                << " frames got no answer (dropped as stale by uvdd, or lost)\n";
  } catch (const client::ClientError& e) {
    throw InputError(e.what());
  }
}

}  // namespace

void add_stream_command(CLI::App& app) {
  auto o = std::make_shared<StreamOptions>();
  CLI::App* command =
      app.add_subcommand("stream", "Publish a video or frames folder to uvdd (demo or live)");
  auto* video = command->add_option("--video", o->video, "Video file")->check(CLI::ExistingFile);
  auto* frames = command->add_option("--frames", o->frames, "Folder of .png/.jpg frames")
                     ->check(CLI::ExistingDirectory);
  auto* embeddings =
      command
          ->add_option("--embeddings", o->embeddings,
                       "Send these embeddings (.npy, frames x dims, e.g. from uvd embed or the "
                       "lab's own encoder) instead of frames, as uvd.frame_embedding_t")
          ->check(CLI::ExistingFile);
  command
      ->add_option("--encoder-fingerprint", o->encoder_fingerprint,
                   "With --embeddings: the encoder's fingerprint (default: from the "
                   ".encoder.json beside the .npy)")
      ->needs(embeddings);
  video->excludes(frames);
  embeddings->excludes(video)->excludes(frames);
  command->add_option("--stream", o->stream, "Stream id")->required();
  auto* demo = command->add_option("--demo", o->demo,
                                   "Record a demo with this episode id (it becomes the task id)");
  auto* live = command->add_option("--live", o->live, "Follow this stored task as a live stream");
  demo->excludes(live);
  command->add_option("--episode", o->episode, "Live: the rollout's episode id")
      ->capture_default_str()
      ->needs(live);
  command->add_option("--fps", o->fps, "Publish rate (default: the video's rate, else 30)")
      ->check(CLI::PositiveNumber);
  command->add_option("--encoding", o->encoding, "Frame encoding on the wire")
      ->capture_default_str()
      ->check(CLI::IsMember({"jpeg", "png", "raw"}));
  add_mode_options(command, o->goal_mode, o->reward_mode);
  command->add_flag("--wait", o->wait, "Demo: wait for the final subgoals and print them as JSON");
  command->add_option("--json", o->json_path, "Where JSON goes ('-' or unset: stdout)");
  add_bus_options(command, o->bus);
  command->callback([o] {
    if (o->demo.empty() && o->live.empty()) throw InputError("give --demo EPISODE or --live TASK");
    run(*o);
  });
}

}  // namespace uvd::cli
