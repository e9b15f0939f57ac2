#pragma once
/// @file Pages of long output lists: uvdd splits a subgoal list or a task list whose message
/// would exceed its --max-output-bytes into pages (each its own message, so each stays within
/// what LCM delivers, ideally one datagram), and receivers join the pages back into the list.
///
/// A page is a copy of the list with a slice of its arrays: `page` / `num_pages` say where it
/// goes, `total_*` how long the whole arrays are. The arrays of pages 0 .. num_pages - 1,
/// concatenated, are the list's; every other field is the same on each page.

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"

namespace uvd::proto {

/// The smallest page budget: a page's fixed fields and one subgoal of a large encoder fit.
inline constexpr std::size_t kMinPageBytes = 16384;

/// The pages of `list` (whose num_* fields match its arrays), in order, each encoding to at
/// most `max_bytes` unless one subgoal alone (or one task) is larger: a page holds at least one.
/// A list that fits is one page. Sets page, num_pages and the totals on every page.
std::vector<uvd::subgoals_t> split_pages(const uvd::subgoals_t& list, std::size_t max_bytes);
/// The same for a task list.
std::vector<uvd::task_list_t> split_pages(const uvd::task_list_t& list, std::size_t max_bytes);

/// Joins pages as they arrive, in any order and with repeats, into whole lists.
///
/// Subgoal lists: a final list may be assembled from pages of several publications of it (uvdd
/// sends a stored task's list again on GET_TASK or a repeated END_DEMO, each time with the same
/// pages), so a page lost once is made up by the next publication; a provisional list only from
/// pages of one publication (one utime). Task lists: pages of one publication.
/// Keeps at most `max_partial` unfinished lists and `max_bytes` of their pages (encoded),
/// dropping the oldest lists beyond either: pages from the bus may be hostile. The default
/// holds the longest demo's list (18,000 subgoals of a 3072-d encoder, ~270 MB) with room.
template <typename Message>
class PageJoiner {
 public:
  explicit PageJoiner(std::size_t max_partial = 64, std::size_t max_bytes = std::size_t{1} << 29)
      : max_partial_(max_partial), max_bytes_(max_bytes) {}
  /// Adds one page; returns the whole list when this page completes it (pages 0 .. n - 1 of it
  /// seen; a one-page list at once). Throws std::invalid_argument naming the field if the
  /// page's paging fields are inconsistent (the page is then ignored).
  std::optional<Message> add(const Message& page);
  /// Encoded bytes of the pages of unfinished lists held.
  std::size_t bytes_held() const { return bytes_; }

 private:
  void drop_oldest();
  struct Partial {
    std::string key;
    std::map<int, Message> pages;  // by page index
    std::size_t bytes = 0;         // their encoded size
  };
  std::size_t max_partial_;
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;        // held in partial_
  std::deque<Partial> partial_;  // oldest first
};

using SubgoalPages = PageJoiner<uvd::subgoals_t>;
using TaskListPages = PageJoiner<uvd::task_list_t>;

}  // namespace uvd::proto
