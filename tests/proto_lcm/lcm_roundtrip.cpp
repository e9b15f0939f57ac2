/// @file lcm_roundtrip TYPE IN OUT: decodes IN (an LCM encoding of TYPE, e.g. "uvd.frame_t")
/// with the generated C++ type and writes its C++ encoding to OUT. The Python bindings' test
/// (python_roundtrip.py) checks that this gives back the bytes Python encoded, for every type.
/// Exit 2 for a type it does not know, 1 if the bytes do not decode.

#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "bot_core/image_metadata_t.hpp"
#include "bot_core/image_t.hpp"
#include "uvd/control_t.hpp"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/image_data_t.hpp"
#include "uvd/reward_t.hpp"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/sim_state_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/stream_status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_info_t.hpp"
#include "uvd/task_list_t.hpp"
#include "uvd/task_t.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
using Roundtrip = std::function<bool(const Bytes& in, Bytes& out)>;

template <typename Message>
std::pair<std::string, Roundtrip> entry(const std::string& name) {
  return {name, [](const Bytes& in, Bytes& out) {
            Message m;
            if (m.decode(in.data(), 0, static_cast<int>(in.size())) != static_cast<int>(in.size()))
              return false;
            out.resize(static_cast<std::size_t>(m.getEncodedSize()));
            return m.encode(out.data(), 0, static_cast<int>(out.size())) ==
                   static_cast<int>(out.size());
          }};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: lcm_roundtrip TYPE IN OUT\n";
    return 2;
  }
  const std::map<std::string, Roundtrip> types = {
      entry<bot_core::image_metadata_t>("bot_core.image_metadata_t"),
      entry<bot_core::image_t>("bot_core.image_t"),
      entry<uvd::control_t>("uvd.control_t"),
      entry<uvd::embedding_t>("uvd.embedding_t"),
      entry<uvd::error_t>("uvd.error_t"),
      entry<uvd::frame_embedding_t>("uvd.frame_embedding_t"),
      entry<uvd::following_t>("uvd.following_t"),
      entry<uvd::frame_t>("uvd.frame_t"),
      entry<uvd::goal_t>("uvd.goal_t"),
      entry<uvd::image_data_t>("uvd.image_data_t"),
      entry<uvd::reward_t>("uvd.reward_t"),
      entry<uvd::sim_action_t>("uvd.sim_action_t"),
      entry<uvd::sim_observation_t>("uvd.sim_observation_t"),
      entry<uvd::sim_state_t>("uvd.sim_state_t"),
      entry<uvd::status_t>("uvd.status_t"),
      entry<uvd::stream_status_t>("uvd.stream_status_t"),
      entry<uvd::subgoals_t>("uvd.subgoals_t"),
      entry<uvd::task_info_t>("uvd.task_info_t"),
      entry<uvd::task_list_t>("uvd.task_list_t"),
      entry<uvd::task_t>("uvd.task_t"),
  };
  const auto it = types.find(argv[1]);
  if (it == types.end()) {
    std::cerr << "lcm_roundtrip: no C++ type " << argv[1] << " (add it to lcm_roundtrip.cpp)\n";
    return 2;
  }
  std::ifstream in(argv[2], std::ios::binary);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Bytes out;
  if (!it->second(bytes, out)) {
    std::cerr << "lcm_roundtrip: " << argv[2] << " is not a whole " << argv[1] << "\n";
    return 1;
  }
  std::ofstream(argv[3], std::ios::binary)
      .write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  return 0;
}
