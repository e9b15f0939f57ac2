#include "proto_lcm/paging.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace uvd::proto {
namespace {

constexpr std::size_t kBudget = 60000;

// A final list of `n` subgoals of a `dim`-d encoder, with thumbnails of `thumb` bytes and
// `missing` missing frames; every value distinct so that a misplaced one shows.
uvd::subgoals_t list_of(int n, int dim, int thumb, int missing) {
  uvd::subgoals_t l{};
  l.utime = 1234;
  l.stream = "cam0";
  l.episode = "long-demo";
  l.is_final = true;
  l.stored = true;
  l.encoder = "pixel:64x48";
  l.num_frames = 10 * n;
  l.dim = dim;
  l.num_dropped = 3;
  for (int k = 0; k < n; ++k) {
    l.subgoals.push_back(10 * k + 9);
    l.subgoal_frames.push_back(10 * k + 12);
    l.budgets.push_back(10);
    std::vector<float> e(static_cast<std::size_t>(dim));
    for (int d = 0; d < dim; ++d) e[static_cast<std::size_t>(d)] = static_cast<float>(k * dim + d);
    l.embeddings.push_back(e);
    uvd::image_data_t t{};
    t.encoding = uvd::image_data_t::ENCODING_JPEG;
    t.width = 96;
    t.height = 72;
    t.data =
        std::vector<std::uint8_t>(static_cast<std::size_t>(thumb), static_cast<std::uint8_t>(k));
    t.size = thumb;
    l.thumbnails.push_back(t);
  }
  for (int m = 0; m < missing; ++m) l.missing_frames.push_back(100000 + m);
  l.num_subgoals = n;
  l.num_missing = missing;
  return l;
}

// What the list is, whatever its paging.
void expect_same_list(const uvd::subgoals_t& got, const uvd::subgoals_t& want) {
  EXPECT_EQ(got.page, 0);
  EXPECT_EQ(got.num_pages, 1);
  EXPECT_EQ(got.num_subgoals, want.num_subgoals);
  EXPECT_EQ(got.subgoals, want.subgoals);
  EXPECT_EQ(got.subgoal_frames, want.subgoal_frames);
  EXPECT_EQ(got.budgets, want.budgets);
  EXPECT_EQ(got.embeddings, want.embeddings);
  ASSERT_EQ(got.thumbnails.size(), want.thumbnails.size());
  for (std::size_t k = 0; k < got.thumbnails.size(); ++k)
    EXPECT_EQ(got.thumbnails[k].data, want.thumbnails[k].data) << k;
  EXPECT_EQ(got.num_missing, want.num_missing);
  EXPECT_EQ(got.missing_frames, want.missing_frames);
  EXPECT_EQ(got.episode, want.episode);
  EXPECT_EQ(got.num_frames, want.num_frames);
  EXPECT_EQ(got.num_dropped, want.num_dropped);
}

TEST(Paging, ALongListIsSplitIntoPagesWithinTheBudgetThatJoinInAnyOrder) {
  // 720 subgoals of a 3072-d encoder with 3 KB thumbnails: about 11 MB as one message.
  const uvd::subgoals_t list = list_of(720, 3072, 3000, 4500);
  ASSERT_GT(list.getEncodedSize(), 10'000'000);
  std::vector<uvd::subgoals_t> pages = split_pages(list, kBudget);
  ASSERT_GT(pages.size(), 100u);
  std::size_t subgoals = 0;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    EXPECT_LE(pages[i].getEncodedSize(), static_cast<int>(kBudget)) << "page " << i;
    EXPECT_EQ(pages[i].page, static_cast<int>(i));
    EXPECT_EQ(pages[i].num_pages, static_cast<int>(pages.size()));
    EXPECT_EQ(pages[i].total_subgoals, 720);
    EXPECT_EQ(pages[i].total_missing, 4500);
    subgoals += pages[i].subgoals.size();
  }
  EXPECT_EQ(subgoals, 720u);
  // Full pages: no page but the last could have taken the next item.
  EXPECT_GT(pages[0].getEncodedSize() + 12 + 4 * 3072 + 3000, static_cast<int>(kBudget));

  std::shuffle(pages.begin(), pages.end(), std::mt19937(7));
  SubgoalPages joiner;
  std::optional<uvd::subgoals_t> whole;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    whole = joiner.add(pages[i]);
    if (i + 1 < pages.size()) {
      ASSERT_FALSE(whole.has_value()) << "complete after " << i + 1 << " pages";
      // A repeat of a page already seen does not complete the list.
      ASSERT_FALSE(joiner.add(pages[0]).has_value());
    }
  }
  ASSERT_TRUE(whole.has_value());
  expect_same_list(*whole, list);
}

TEST(Paging, AShortListIsOnePageAndComesBackAtOnce) {
  const uvd::subgoals_t list = list_of(5, 512, 2000, 3);
  const std::vector<uvd::subgoals_t> pages = split_pages(list, kBudget);
  ASSERT_EQ(pages.size(), 1u);
  EXPECT_EQ(pages[0].getEncodedSize(), list.getEncodedSize());
  SubgoalPages joiner;
  const auto whole = joiner.add(pages[0]);
  ASSERT_TRUE(whole.has_value());
  expect_same_list(*whole, list);
  // An empty provisional list is one page too.
  uvd::subgoals_t empty = list_of(0, 512, 0, 0);
  empty.is_final = false;
  ASSERT_EQ(split_pages(empty, kBudget).size(), 1u);
  EXPECT_TRUE(joiner.add(split_pages(empty, kBudget)[0]).has_value());
}

TEST(Paging, ASubgoalLargerThanTheBudgetGetsAPageOfItsOwn) {
  const uvd::subgoals_t list = list_of(3, 4096, 50000, 0);  // ~66 KB each
  const std::vector<uvd::subgoals_t> pages = split_pages(list, kMinPageBytes);
  ASSERT_EQ(pages.size(), 3u);
  for (const auto& p : pages) EXPECT_EQ(p.num_subgoals, 1);
}

TEST(Paging, AFinalListIsJoinedFromTwoPublicationsThatEachLostPages) {
  const uvd::subgoals_t list = list_of(40, 3072, 3000, 10);
  std::vector<uvd::subgoals_t> first = split_pages(list, kBudget);
  ASSERT_GE(first.size(), 6u);
  uvd::subgoals_t again = list;
  again.utime = 9999;  // a later publication (GET_TASK, repeated END_DEMO)
  again.num_dropped = -1;
  std::vector<uvd::subgoals_t> second = split_pages(again, kBudget);
  SubgoalPages joiner;
  // The first publication loses its odd pages, the second its even ones.
  for (std::size_t i = 0; i < first.size(); i += 2) ASSERT_FALSE(joiner.add(first[i]));
  std::optional<uvd::subgoals_t> whole;
  for (std::size_t i = 1; i < second.size(); i += 2) whole = joiner.add(second[i]);
  ASSERT_TRUE(whole.has_value());
  expect_same_list(*whole, list);
}

TEST(Paging, PagesOfTwoProvisionalListsAreNotMixed) {
  uvd::subgoals_t a = list_of(40, 3072, 3000, 0);
  a.is_final = false;
  a.stored = false;
  uvd::subgoals_t b = a;
  b.utime = a.utime + 1;
  b.embeddings[0][0] = -1;  // a later list differs
  std::vector<uvd::subgoals_t> pa = split_pages(a, kBudget);
  std::vector<uvd::subgoals_t> pb = split_pages(b, kBudget);
  SubgoalPages joiner;
  for (std::size_t i = 1; i < pa.size(); ++i) ASSERT_FALSE(joiner.add(pa[i]));
  // Page 0 of the later list does not complete the earlier one.
  ASSERT_FALSE(joiner.add(pb[0]));
  const auto whole = joiner.add(pa[0]);
  ASSERT_TRUE(whole.has_value());
  EXPECT_EQ(whole->embeddings[0][0], 0.0f);
  EXPECT_EQ(whole->utime, a.utime);
}

TEST(Paging, InconsistentPagesAreRefusedNamingTheField) {
  const uvd::subgoals_t list = list_of(40, 3072, 3000, 0);
  std::vector<uvd::subgoals_t> pages = split_pages(list, kBudget);
  SubgoalPages joiner;
  const auto refused = [&](uvd::subgoals_t p, const std::string& field) {
    try {
      joiner.add(p);
      ADD_FAILURE() << "accepted a page with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  uvd::subgoals_t p = pages[1];
  p.page = p.num_pages;
  refused(p, "subgoals_t.page");
  p = pages[1];
  p.num_pages = 0;
  refused(p, "subgoals_t.num_pages");
  // Pages that claim more subgoals than they hold.
  uvd::subgoals_t one = split_pages(list_of(2, 16, 10, 0), kBudget)[0];
  one.total_subgoals = 3;
  refused(one, "subgoals_t.total_subgoals");
  // A hostile page count allocates nothing: the page waits for the others.
  p = pages[1];
  p.num_pages = 2147483647;
  EXPECT_FALSE(joiner.add(p).has_value());
}

TEST(Paging, HostilePagesThatNeverCompleteAListHoldBoundedMemory) {
  const uvd::subgoals_t list = list_of(40, 3072, 3000, 0);
  const std::vector<uvd::subgoals_t> pages = split_pages(list, kBudget);
  constexpr std::size_t kHeld = 1 << 20;
  SubgoalPages joiner(8, kHeld);
  // One list of 2^31 - 1 pages, each page a new index; then 100 lists of one page each.
  for (int i = 0; i < 200; ++i) {
    uvd::subgoals_t p = pages[0];
    p.num_pages = 2147483647;
    p.page = i;
    EXPECT_FALSE(joiner.add(p).has_value());
    EXPECT_LE(joiner.bytes_held(), kHeld);
  }
  for (int i = 0; i < 100; ++i) {
    uvd::subgoals_t p = pages[0];
    p.episode = "junk-" + std::to_string(i);
    EXPECT_FALSE(joiner.add(p).has_value());
    EXPECT_LE(joiner.bytes_held(), kHeld);
  }
  // A real list is still joined.
  std::optional<uvd::subgoals_t> whole;
  for (const auto& p : pages) whole = joiner.add(p);
  ASSERT_TRUE(whole.has_value());
  expect_same_list(*whole, list);
}

TEST(Paging, ALargeTaskLibraryIsSplitAndJoined) {
  uvd::task_list_t list{};
  list.utime = 77;
  for (int t = 0; t < 2000; ++t) {
    uvd::task_info_t info{};
    info.id = "task-" + std::to_string(t);
    info.encoder = "onnx:resnet50:0123456789abcdef";
    info.dim = 2048;
    info.num_frames = 300;
    info.num_subgoals = 12;
    for (int k = 0; k < 12; ++k) {
      info.subgoals.push_back(25 * k + t % 7);
      info.budgets.push_back(25);
    }
    list.tasks.push_back(info);
  }
  list.num_tasks = 2000;
  std::vector<uvd::task_list_t> pages = split_pages(list, kBudget);
  ASSERT_GE(pages.size(), 3u);
  for (const auto& p : pages) EXPECT_LE(p.getEncodedSize(), static_cast<int>(kBudget));
  std::reverse(pages.begin(), pages.end());
  TaskListPages joiner;
  std::optional<uvd::task_list_t> whole;
  for (const auto& p : pages) whole = joiner.add(p);
  ASSERT_TRUE(whole.has_value());
  ASSERT_EQ(whole->num_tasks, 2000);
  ASSERT_EQ(whole->tasks.size(), 2000u);
  for (int t = 0; t < 2000; ++t) {
    EXPECT_EQ(whole->tasks[static_cast<std::size_t>(t)].id, "task-" + std::to_string(t));
    EXPECT_EQ(whole->tasks[static_cast<std::size_t>(t)].subgoals, list.tasks[t].subgoals);
  }
}

}  // namespace
}  // namespace uvd::proto
