#pragma once
/// @file A set of non-negative frame indices kept as disjoint ranges, so a gap of any length
/// costs one entry.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace uvd::uvdd {

/// The smallest and largest index an add() newly covered.
struct NewlyAdded {
  int first = 0;  ///< Smallest index that was not in the set before.
  int last = 0;   ///< Largest index that was not in the set before.
};

/// Frame indices as merged ranges [first, last].
class IndexRanges {
 public:
  /// Adds every index of [first, last] (first <= last); nullopt if all were already in.
  std::optional<NewlyAdded> add(int first, int last);
  /// Adds one index; false if it was already in.
  bool add(int index) { return add(index, index).has_value(); }
  /// True if `index` is in the set.
  bool contains(int index) const;
  /// Number of indices in the set.
  std::int64_t count() const { return count_; }
  /// True if the set is empty.
  bool empty() const { return ranges_.empty(); }
  /// The largest index (the set must not be empty).
  int max() const { return ranges_.rbegin()->second; }
  /// Every index, ascending.
  std::vector<int> indices() const;

 private:
  // The first range that may touch `index` (ends at or after index - 1).
  std::map<int, int>::iterator first_touching(int index);

  std::map<int, int> ranges_;  // first -> last, disjoint and not adjacent
  std::int64_t count_ = 0;
};

}  // namespace uvd::uvdd
