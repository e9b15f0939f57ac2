/// @file IndexRanges.

#include "daemon/uvdd/index_ranges.h"

#include <algorithm>
#include <iterator>

namespace uvd::uvdd {

std::map<int, int>::iterator IndexRanges::first_touching(int index) {
  auto it = ranges_.upper_bound(index);
  if (it != ranges_.begin()) {
    const auto previous = std::prev(it);
    if (static_cast<std::int64_t>(previous->second) + 1 >= index) return previous;
  }
  return it;
}

std::optional<NewlyAdded> IndexRanges::add(int first, int last) {
  // The uncovered part of [first, last]: its smallest and largest index, and its size.
  std::optional<NewlyAdded> added;
  std::int64_t covered = 0;
  std::int64_t cursor = first;  // the smallest index of [first, last] not yet looked at
  const auto uncover = [&](std::int64_t from, std::int64_t to) {
    if (!added) added = NewlyAdded{static_cast<int>(from), 0};
    added->last = static_cast<int>(to);
  };
  auto it = first_touching(first);
  for (auto j = it; j != ranges_.end() && j->first <= last; ++j) {
    if (j->first > cursor) uncover(cursor, j->first - 1);
    covered += std::min(j->second, last) - std::max(j->first, first) + 1;
    cursor = std::max<std::int64_t>(cursor, static_cast<std::int64_t>(j->second) + 1);
  }
  if (cursor <= last) uncover(cursor, last);
  if (!added) return std::nullopt;
  count_ += static_cast<std::int64_t>(last) - first + 1 - std::max<std::int64_t>(covered, 0);

  // Merge [first, last] with every range it overlaps or touches.
  int merged_first = first;
  int merged_last = last;
  while (it != ranges_.end() && static_cast<std::int64_t>(it->first) <= std::int64_t{last} + 1) {
    merged_first = std::min(merged_first, it->first);
    merged_last = std::max(merged_last, it->second);
    it = ranges_.erase(it);
  }
  ranges_.emplace(merged_first, merged_last);
  return added;
}

bool IndexRanges::contains(int index) const {
  auto it = ranges_.upper_bound(index);
  if (it == ranges_.begin()) return false;
  return std::prev(it)->second >= index;
}

std::vector<int> IndexRanges::indices() const {
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(count_));
  for (const auto& [first, last] : ranges_)
    for (std::int64_t i = first; i <= last; ++i) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace uvd::uvdd
