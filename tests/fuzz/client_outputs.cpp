/// @file Fuzz target: the client side of the bus. Raw bytes published on uvdd's output channels
/// (goal_t, subgoals_t pages, error_t, status_t, task_list_t pages, following_t, embedding_t;
/// tests/fuzz/client_records.h) reach a real Client over memq://: the bus's wire checks, the
/// decoding, the joining of pages, the inbox and the wait_* helpers that read it. What the
/// client hands its callbacks is then read as a consumer would, trusting every count field: a
/// list whose counts disagree with its arrays aborts (a bug, not a hostile input).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "tests/fuzz/client_records.h"
#include "tests/proto_lcm/wire_bytes.h"

namespace {

using namespace uvd;

// The names the seed corpus uses, so that the wait_* helpers find what it sends.
constexpr const char* kStream = "cam0";
constexpr const char* kEpisode = "fuzz_task";

void require(bool ok) {
  if (!ok) std::abort();
}

// Reads every element a consumer would, by the counts.
void read_list(const subgoals_t& s) {
  require(s.num_subgoals == static_cast<int>(s.subgoals.size()));
  require(s.subgoal_frames.size() == s.subgoals.size() && s.budgets.size() == s.subgoals.size());
  require(s.embeddings.size() == s.subgoals.size() && s.thumbnails.size() == s.subgoals.size());
  require(s.num_missing == static_cast<int>(s.missing_frames.size()));
  volatile float sum = 0;
  for (int k = 0; k < s.num_subgoals; ++k) {
    require(static_cast<int>(s.embeddings[k].size()) == s.dim);
    for (int d = 0; d < s.dim; ++d) sum = sum + s.embeddings[k][d];
    require(s.thumbnails[k].size == static_cast<int>(s.thumbnails[k].data.size()));
  }
}

void read_tasks(const task_list_t& l) {
  require(l.num_tasks == static_cast<int>(l.tasks.size()));
  for (const task_info_t& t : l.tasks) {
    require(t.num_subgoals == static_cast<int>(t.subgoals.size()));
    require(t.budgets.size() == t.subgoals.size());
  }
}

void read_status(const status_t& s) {
  require(s.num_streams == static_cast<int>(s.streams.size()));
  volatile std::size_t chars = 0;
  for (const stream_status_t& st : s.streams)
    chars = chars + st.stream.size() + st.episode.size() + st.task_id.size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<bus::Bus> bus = [] {
    auto b = bus::make_lcm_bus("memq://");
    b->set_fault_handler([](const bus::Received&, const std::string&) {});  // quiet
    return b;
  }();
  client::Client client(*bus, "FUZZ_");
  client.on_subgoals(read_list);
  client.on_tasks(read_tasks);
  client.on_status(read_status);
  client.on_embedding(
      [](const embedding_t& e) { require(e.dim == static_cast<int>(e.values.size())); });
  for (const fuzz::Record& r : fuzz::parse_records(data, size))
    bus->publish(fuzz::output_channel(client.channels(), r.output),
                 proto::testing::RawBytes{r.bytes});
  while (client.handle(0) > 0) {
  }
  // The helpers that look for answers in what arrived (timeout 0: nothing more comes).
  constexpr std::chrono::milliseconds kNow{0};
  try {
    read_list(client.wait_final_subgoals(kStream, kEpisode, kNow));
  } catch (const client::ClientError&) {
  }
  try {
    client.wait_goal(kStream, kEpisode, 0, kNow);
  } catch (const client::ClientError&) {
  }
  try {
    read_status(client.wait_status(kNow));
  } catch (const client::ClientError&) {
  }
  try {
    read_tasks(client.wait_tasks(kNow));
  } catch (const client::ClientError&) {
  }
  while (bus->handle(0) >
         0) {  // what the client sent (nobody listens), so the next input starts clean
  }
  return 0;
}
