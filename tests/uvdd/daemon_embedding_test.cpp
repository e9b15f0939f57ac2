/// @file uvdd in-process over memq://: embeddings a sender computed (uvd.frame_embedding_t) are
/// served exactly like the embeddings of frames uvdd decodes, under the sender's encoder, which
/// is never mixed with another; bad ones get errors naming the field.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "daemon/encode/encoder.h"
#include "proto_lcm/image_codec.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;

constexpr int kStage = 40;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, kStage, 160, 120); }

// What uvdd's encoder makes of frame t sent as PNG: what a sender with the same encoder sends.
std::vector<float> embed(encode::Encoder& encoder, int t) {
  const Embedding e =
      encoder.encode_one(proto::decode(proto::encode(scene(t), uvd::image_data_t::ENCODING_PNG)));
  return {e.data(), e.data() + e.size()};
}

// Bytes sent as they are, through Bus::publish() (which takes anything lcm-gen-like).
struct RawBytes {
  std::vector<std::uint8_t> bytes;
  int getEncodedSize() const { return static_cast<int>(bytes.size()); }
  int encode(void* buf, int offset, int maxlen) const {
    if (offset + getEncodedSize() > maxlen) return -1;
    std::memcpy(static_cast<std::uint8_t*>(buf) + offset, bytes.data(), bytes.size());
    return getEncodedSize();
  }
};

uvd::subgoals_t record_frames(Harness& h, const std::string& stream, const std::string& id) {
  h.client->begin_demo(stream, id);
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_frame(stream, id, t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo(stream, id, 3 * kStage);
  return h.client->wait_final_subgoals(stream, id);
}

TEST(DaemonEmbeddings, SentEmbeddingsGiveTheSubgoalsAndGoalsOfTheFrames) {
  Harness h("embeddings_same");
  const std::string fingerprint = h.encoder->fingerprint();
  const uvd::subgoals_t from_frames = record_frames(h, "cam0", "img");

  h.client->begin_demo("cam1", "emb");
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_embedding("cam1", "emb", t, client::Role::kDemo, fingerprint,
                             embed(*h.encoder, t), h.encoder->name());
  h.client->end_demo("cam1", "emb", 3 * kStage);
  const uvd::subgoals_t from_embeddings = h.client->wait_final_subgoals("cam1", "emb");
  ASSERT_TRUE(from_embeddings.stored);
  EXPECT_EQ(from_embeddings.encoder, fingerprint);
  EXPECT_EQ(from_embeddings.subgoals, from_frames.subgoals);
  EXPECT_EQ(from_embeddings.budgets, from_frames.budgets);
  EXPECT_EQ(from_embeddings.embeddings, from_frames.embeddings);
  EXPECT_EQ(h.store->get("emb")->frames, h.store->get("img")->frames);
  // No images: no thumbnails.
  for (const auto& t : from_embeddings.thumbnails) EXPECT_EQ(t.size, 0);

  // Live: one stream sends frames, another the same frames' embeddings; both follow "img".
  h.client->follow_task("arm0", "img");
  h.client->follow_task("arm1", "img");
  for (int i = 0; i < 3 * kStage; i += 3) {
    h.client->send_frame("arm0", "r", i, client::Role::kLive, scene(i), client::Encoding::kPng);
    h.client->send_embedding("arm1", "r", i, client::Role::kLive, fingerprint,
                             embed(*h.encoder, i));
    const uvd::goal_t a = h.client->wait_goal("arm0", "r", i);
    const uvd::goal_t b = h.client->wait_goal("arm1", "r", i);
    ASSERT_EQ(a.goal_index, b.goal_index) << i;
    ASSERT_EQ(a.next_goal_index, b.next_goal_index) << i;
    ASSERT_EQ(a.distance, b.distance) << i;
    ASSERT_EQ(a.reward.total, b.reward.total) << i;
  }
  EXPECT_TRUE(h.errors.empty()) << h.errors.front().code << ": " << h.errors.front().text;
}

// A lab's own encoder, unknown to uvdd: its task is followed by its embeddings, never by frames
// uvdd embeds, and a demo never mixes two encoders.
TEST(DaemonEmbeddings, TheSendersEncoderIsItsOwnAndNeverMixed) {
  Harness h("embeddings_own");
  const auto vit = [](int t) {  // 4-d, three plateaus like the scene's stages
    const float s = static_cast<float>(t / kStage);
    return std::vector<float>{s, 2 * s, 1.0f - s, 0.5f + 0.001f * static_cast<float>(t % kStage)};
  };
  h.client->begin_demo("cam", "vit-task");
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_embedding("cam", "vit-task", t, client::Role::kDemo, "lab:vit-b16:42", vit(t));
  // A frame in the same demo: another encoder, refused, and the demo is not spoilt.
  h.client->send_frame("cam", "vit-task", 3 * kStage, client::Role::kDemo, scene(0));
  h.client->end_demo("cam", "vit-task", 3 * kStage);
  const uvd::subgoals_t list = h.client->wait_final_subgoals("cam", "vit-task");
  EXPECT_EQ(list.encoder, "lab:vit-b16:42");
  EXPECT_EQ(list.dim, 4);
  EXPECT_EQ(list.num_frames, 3 * kStage);
  const uvd::error_t* mixed = h.wait_error("encoder_mismatch");
  ASSERT_NE(mixed, nullptr);
  EXPECT_NE(mixed->text.find("encoder: '" + h.encoder->fingerprint() + "'"), std::string::npos)
      << mixed->text;
  ASSERT_TRUE(list.stored);  // one stray frame past the end; nothing missing inside

  h.errors.clear();
  h.client->follow_task("arm", "vit-task");
  h.client->send_embedding("arm", "r", 0, client::Role::kLive, "lab:vit-b16:42", vit(100));
  EXPECT_EQ(h.client->wait_goal("arm", "r", 0).num_goals, list.num_subgoals);
  // Live frames are newest-wins: each is sent once the previous one was answered.
  const std::vector<std::function<void(int)>> others = {
      [&](int i) { h.client->send_frame("arm", "r", i, client::Role::kLive, scene(1)); },
      [&](int i) {
        h.client->send_embedding("arm", "r", i, client::Role::kLive, "lab:vit-b16:43", vit(100));
      },
      [&](int i) {
        h.client->send_embedding("arm", "r", i, client::Role::kLive, "lab:vit-b16:42", {1, 2, 3});
      }};
  for (int frame = 1; frame <= 3; ++frame) {
    others[static_cast<std::size_t>(frame - 1)](frame);
    try {
      h.client->wait_goal("arm", "r", frame);
      ADD_FAILURE() << "frame " << frame << " of another encoder got a goal";
    } catch (const client::ClientError& e) {
      ASSERT_TRUE(e.error.has_value()) << e.what();
      EXPECT_EQ(e.error->code, "encoder_mismatch") << frame;
      EXPECT_NE(e.error->text.find("task 'vit-task' are lab:vit-b16:42 (4-d)"), std::string::npos)
          << e.error->text;
    }
  }
}

TEST(DaemonEmbeddings, BadEmbeddingsAreRefusedNamingTheFieldAndOthersAreServed) {
  Harness h("embeddings_bad");
  record_frames(h, "cam0", "img");
  h.client->follow_task("good", "img");
  const std::string fp = h.encoder->fingerprint();
  const std::vector<float> good = embed(*h.encoder, 5);
  std::vector<float> nan = good;
  nan[17] = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> inf = good;
  inf[3] = std::numeric_limits<float>::infinity();
  // Issue 23, finding 14: finite, but squared distances overflow float (3e38 was stored).
  std::vector<float> huge = good;
  huge[9] = 3e38F;
  std::vector<float> too_large = good;
  too_large[2] = -2e16F;
  struct Case {
    std::string encoder;
    std::vector<float> values;
    std::int8_t role;
    std::string code, mention;
  };
  const std::vector<Case> cases = {
      {fp, nan, uvd::frame_t::ROLE_LIVE, "bad_embedding", "values[17]: nan is not finite"},
      {fp, inf, uvd::frame_t::ROLE_LIVE, "bad_embedding", "values[3]: inf is not finite"},
      {fp, huge, uvd::frame_t::ROLE_LIVE, "bad_embedding", "values[9]: 3e+38 is too large"},
      {fp, too_large, uvd::frame_t::ROLE_LIVE, "bad_embedding",
       "values[2]: -2e+16 is too large: |value| must be at most 1e+16"},
      {fp, {}, uvd::frame_t::ROLE_LIVE, "bad_field", "dim: 0 is not in 1 .. 65536"},
      {"", good, uvd::frame_t::ROLE_LIVE, "bad_field", "encoder: is empty"},
      {"my encoder", good, uvd::frame_t::ROLE_LIVE, "bad_field", "encoder: contains character"},
      {fp, good, 9, "bad_field", "role: unknown value 9"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    h.client->send_embedding("bad", "r", static_cast<int>(k), static_cast<client::Role>(c.role),
                             c.encoder, c.values);
    h.client->send_frame("good", "g", static_cast<int>(k), client::Role::kLive, scene(5),
                         client::Encoding::kPng);
    try {
      h.client->wait_goal("bad", "r", static_cast<int>(k));
      ADD_FAILURE() << "case " << k << " got a goal";
    } catch (const client::ClientError& e) {
      ASSERT_TRUE(e.error.has_value()) << e.what();
      EXPECT_EQ(e.error->code, c.code) << k;
      EXPECT_NE(e.error->text.find(c.mention), std::string::npos) << e.error->text;
      EXPECT_EQ(e.error->channel, h.client->channels().frame_embedding);
    }
    EXPECT_EQ(h.client->wait_goal("good", "g", static_cast<int>(k)).stream, "good");
  }
}

// Issue 23, finding 14: a frame_embedding_t whose dim says 10 but which carries 16 values was
// decoded as its first 10 values, the rest silently dropped. lcm-gen's encode() writes dim
// values, so the message is built here as a sender that writes its own bytes would: encoded
// with dim 10, then the 6 other values after them. It is refused naming dim, and the stream
// next to it is served.
TEST(DaemonEmbeddings, ValuesBeyondDimAreRefusedNamingDim) {
  Harness h("embeddings_dim");
  record_frames(h, "cam0", "img");
  h.client->follow_task("good", "img");
  uvd::frame_embedding_t m{};
  m.utime = 1;
  m.stream = "bad";
  m.episode = "r";
  m.frame_index = 0;
  m.role = uvd::frame_t::ROLE_LIVE;
  m.encoder = h.encoder->fingerprint();
  m.dim = 10;
  m.values.assign(10, 0.5F);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  for (int k = 0; k < 6; ++k) bytes.insert(bytes.end(), {0x3f, 0x00, 0x00, 0x00});  // 0.5F
  const std::size_t before = h.errors.size();
  h.bus->publish(h.client->channels().frame_embedding, RawBytes{bytes});
  h.client->send_frame("good", "g", 0, client::Role::kLive, scene(5), client::Encoding::kPng);
  EXPECT_EQ(h.client->wait_goal("good", "g", 0).stream, "good");
  const uvd::error_t* found = nullptr;
  const bool answered = h.pump_until(
      [&] {
        for (std::size_t i = before; i < h.errors.size(); ++i)
          if (h.errors[i].channel == h.client->channels().frame_embedding) found = &h.errors[i];
        return found != nullptr;
      },
      5);
  std::string seen;
  for (std::size_t i = before; i < h.errors.size(); ++i)
    seen += "\n  " + h.errors[i].code + ": " + h.errors[i].text;
  ASSERT_TRUE(answered) << "no error on " << h.client->channels().frame_embedding
                        << "; got:" << seen;
  EXPECT_EQ(found->code, "malformed_message");
  EXPECT_NE(found->text.find("dim: 10 declared, but 16 values follow"), std::string::npos)
      << found->text;
}

}  // namespace
}  // namespace uvd::uvdd
