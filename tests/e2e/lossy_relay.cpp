/// @file lossy_relay: joins two LCM URLs and forwards uvd traffic between them, dropping each
/// message with a given probability: datagram loss for the end-to-end tests (this kernel has
/// no netem). Inputs (FRAME, CONTROL) go from --clients to --daemon, outputs (SUBGOALS, GOAL,
/// ERROR, STATUS, TASKS, FOLLOWING, EMBEDDING) from --daemon to --clients. The direction follows
/// the channel name, so the relay never hears its own republished messages as something to forward
/// again. Run it inside tests/e2e/netns_run.sh with ttl=0 URLs on different groups and ports.
/// On SIGTERM or SIGINT it prints, per direction and channel, how many messages it forwarded
/// and dropped, and exits 0.
///
/// LCM splits a message over 64 KB into fragments; the receiver discards a message one of whose
/// fragments is lost. The relay sees whole messages, so it drops whole messages with
/// probability p: exactly what losing a single-datagram message is, and a lower loss than a
/// link with datagram loss p inflicts on an n-fragment message (1 - (1-p)^n).
///
/// --lose NAME:INDEX drops one chosen message besides (e.g. CONTROL:0, the first control
/// message), for tests of one loss at a known place.
///
/// Usage: lossy_relay --clients URL --daemon URL --prefix P --loss 0.2 --seed 1 [--lose ...]

#include <poll.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "proto_lcm/channels.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void request_stop(int) { g_stop = 1; }

struct Counts {
  std::int64_t forwarded = 0;
  std::int64_t dropped = 0;
};

/// Messages to drop whatever the draw says: by channel name without the prefix, the indices
/// (0 = the channel's first message through the relay).
using ForcedLosses = std::map<std::string, std::set<std::int64_t>>;

/// One channel's drop decisions and counts. Each channel draws from its own generator, seeded
/// from the seed and the channel name without the prefix, so the n-th message of a channel
/// meets the same fate in every run, whatever the other channels carry meanwhile.
struct ChannelState {
  ChannelState(std::uint64_t seed, const std::string& name) {
    std::seed_seq sequence(name.begin(), name.end());
    std::vector<std::uint64_t> words(2);
    sequence.generate(words.begin(), words.end());
    rng.seed(seed ^ words[0] ^ (words[1] << 1));
  }
  std::mt19937_64 rng;
  Counts counts;
};

/// One direction: what arrives on the subscribed channels goes out on `to`, or is dropped.
class Direction {
 public:
  Direction(std::string name, lcm::LCM& to, double loss, std::uint64_t seed, std::string prefix,
            const ForcedLosses& forced)
      : name_(std::move(name)),
        to_(to),
        drop_(loss),
        seed_(seed),
        prefix_(std::move(prefix)),
        forced_(forced) {}

  void on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const std::string name = channel.substr(prefix_.size());  // subscribed: it has the prefix
    ChannelState& state = channels_.try_emplace(channel, seed_, name).first->second;
    const std::int64_t index = state.counts.forwarded + state.counts.dropped;
    const bool drawn = drop_(state.rng);  // drawn always: --lose leaves the other draws alone
    const auto forced = forced_.find(name);
    if (drawn || (forced != forced_.end() && forced->second.count(index) != 0)) {
      ++state.counts.dropped;
      return;
    }
    to_.publish(channel, buffer->data, buffer->data_size);
    ++state.counts.forwarded;
  }

  void print(std::ostream& out) const {
    Counts total;
    for (const auto& [channel, state] : channels_) {
      out << name_ << " " << channel << " forwarded " << state.counts.forwarded << " dropped "
          << state.counts.dropped << "\n";
      total.forwarded += state.counts.forwarded;
      total.dropped += state.counts.dropped;
    }
    out << name_ << " total forwarded " << total.forwarded << " dropped " << total.dropped << "\n";
  }

 private:
  std::string name_;
  lcm::LCM& to_;
  std::bernoulli_distribution drop_;
  std::uint64_t seed_;
  std::string prefix_;
  const ForcedLosses& forced_;
  std::map<std::string, ChannelState> channels_;
};

// "NAME:INDEX" (e.g. "CONTROL:0") into `forced`.
void add_forced_loss(const std::string& text, ForcedLosses& forced) {
  const auto colon = text.rfind(':');
  std::size_t used = 0;
  std::int64_t index = -1;
  try {
    if (colon != std::string::npos) index = std::stoll(text.substr(colon + 1), &used);
  } catch (const std::exception&) {
  }
  if (colon == std::string::npos || colon == 0 || index < 0 || used != text.size() - colon - 1)
    throw CLI::ValidationError("--lose", "'" + text + "' is not NAME:INDEX (e.g. CONTROL:0)");
  forced[text.substr(0, colon)].insert(index);
}

void check_started(const lcm::LCM& lcm, const std::string& url, const std::string& option) {
  if (!lcm.good()) throw CLI::ValidationError(option, "LCM cannot start on '" + url + "'");
}

}  // namespace

int main(int argc, char** argv) {
  std::string clients_url;
  std::string daemon_url;
  std::string prefix = uvd::proto::kDefaultPrefix;
  std::vector<std::string> lose;
  double loss = 0;
  std::uint64_t seed = 1;
  CLI::App app("Forwards uvd traffic between two LCM URLs, dropping a share of the messages");
  app.add_option("--clients", clients_url, "LCM URL of the senders (clients)")->required();
  app.add_option("--daemon", daemon_url, "LCM URL of uvdd")->required();
  app.add_option("--prefix", prefix, "uvdd's channel prefix")->capture_default_str();
  app.add_option("--loss", loss, "Probability of dropping each message")
      ->required()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", seed, "Seed of the drop decisions")->capture_default_str();
  app.add_option("--lose", lose,
                 "Also drop this message, NAME:INDEX: the channel without the prefix and the "
                 "message's index on it, from 0 (e.g. CONTROL:0)");
  CLI11_PARSE(app, argc, argv);

  try {
    ForcedLosses forced;
    for (const std::string& text : lose) add_forced_loss(text, forced);
    lcm::LCM clients(clients_url);
    check_started(clients, clients_url, "--clients");
    lcm::LCM daemon(daemon_url);
    check_started(daemon, daemon_url, "--daemon");
    Direction to_daemon("to_daemon", daemon, loss, seed, prefix, forced);
    Direction to_clients("to_clients", clients, loss, seed, prefix, forced);

    const uvd::proto::Channels ch(prefix);
    for (const std::string& channel : {ch.frame, ch.control})
      clients.subscribe(channel, &Direction::on_message, &to_daemon);
    for (const std::string& channel :
         {ch.subgoals, ch.goal, ch.error, ch.status, ch.tasks, ch.following, ch.embedding})
      daemon.subscribe(channel, &Direction::on_message, &to_clients);

    std::signal(SIGTERM, request_stop);
    std::signal(SIGINT, request_stop);
    // getFileno() opens the receive sockets, so once this line is out nothing is missed.
    pollfd fds[2] = {{clients.getFileno(), POLLIN, 0}, {daemon.getFileno(), POLLIN, 0}};
    std::cout << "lossy_relay: loss " << loss << ", seed " << seed << ", " << clients_url << " <-> "
              << daemon_url << std::endl;
    while (g_stop == 0) {
      if (::poll(fds, 2, 100) <= 0) continue;  // timeout, or a signal (EINTR)
      if ((fds[0].revents & POLLIN) != 0) clients.handle();
      if ((fds[1].revents & POLLIN) != 0) daemon.handle();
    }
    to_daemon.print(std::cout);
    to_clients.print(std::cout);
    std::cout << std::flush;
  } catch (const CLI::Error& e) {
    return app.exit(e);
  }
  return 0;
}
