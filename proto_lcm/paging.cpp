/// @file Pages of long output lists.

#include "proto_lcm/paging.h"

#include <fmt/format.h>

#include <stdexcept>

namespace uvd::proto {
namespace {

constexpr std::size_t kIntBytes = 4;

// Fills pages with items in order: an item goes on the current page unless the page already
// holds one and the item would take it over the budget.
template <typename Message>
class Pager {
 public:
  Pager(const Message& empty, std::size_t max_bytes)
      : empty_(empty), fixed_(static_cast<std::size_t>(empty.getEncodedSize())), max_(max_bytes) {
    start_page();
  }
  // The page the next item, of `bytes` encoded, goes on.
  Message& page_for(std::size_t bytes) {
    if (items_ > 0 && size_ + bytes > max_) start_page();
    size_ += bytes;
    ++items_;
    return pages_.back();
  }
  std::vector<Message> finish() {
    for (std::size_t i = 0; i < pages_.size(); ++i) {
      pages_[i].page = static_cast<int>(i);
      pages_[i].num_pages = static_cast<int>(pages_.size());
    }
    return std::move(pages_);
  }

 private:
  void start_page() {
    pages_.push_back(empty_);
    size_ = fixed_;
    items_ = 0;
  }
  const Message& empty_;
  const std::size_t fixed_;
  const std::size_t max_;
  std::vector<Message> pages_;
  std::size_t size_ = 0;
  std::size_t items_ = 0;
};

void check_paging(const char* type, int page, int num_pages) {
  if (num_pages < 1)
    throw std::invalid_argument(fmt::format("{}.num_pages: {} (at least 1)", type, num_pages));
  if (page < 0 || page >= num_pages)
    throw std::invalid_argument(
        fmt::format("{}.page: {} is not in 0 .. num_pages - 1 = {}", type, page, num_pages - 1));
}

void check_total(const char* type, const char* field, int total, std::size_t joined) {
  if (static_cast<std::size_t>(total) != joined)
    throw std::invalid_argument(
        fmt::format("{}.{}: {}, but the pages hold {}", type, field, total, joined));
}

// Per type: what identifies one list among the pages, and how pages are joined.

std::string list_key(const uvd::subgoals_t& p) {
  check_paging("subgoals_t", p.page, p.num_pages);
  // A final list is the same on every publication; a provisional one changes each time.
  return fmt::format("{}\n{}\n{}{}\n{}\n{} {} {} {} {}\n{}", p.stream, p.episode, p.is_final,
                     p.stored, p.encoder, p.num_frames, p.dim, p.num_pages, p.total_subgoals,
                     p.total_missing, p.is_final ? 0 : p.utime);
}

std::string list_key(const uvd::task_list_t& p) {
  check_paging("task_list_t", p.page, p.num_pages);
  return fmt::format("{} {} {}", p.utime, p.num_pages, p.total_tasks);
}

void clear_items(uvd::subgoals_t& m) {
  m.num_subgoals = 0;
  m.subgoals.clear();
  m.subgoal_frames.clear();
  m.budgets.clear();
  m.embeddings.clear();
  m.thumbnails.clear();
  m.num_missing = 0;
  m.missing_frames.clear();
}

void clear_items(uvd::task_list_t& m) {
  m.num_tasks = 0;
  m.tasks.clear();
}

template <typename T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

void append_items(uvd::subgoals_t& whole, const uvd::subgoals_t& page) {
  append(whole.subgoals, page.subgoals);
  append(whole.subgoal_frames, page.subgoal_frames);
  append(whole.budgets, page.budgets);
  append(whole.embeddings, page.embeddings);
  append(whole.thumbnails, page.thumbnails);
  append(whole.missing_frames, page.missing_frames);
}

void append_items(uvd::task_list_t& whole, const uvd::task_list_t& page) {
  append(whole.tasks, page.tasks);
}

void finish_join(uvd::subgoals_t& whole) {
  check_total("subgoals_t", "total_subgoals", whole.total_subgoals, whole.subgoals.size());
  check_total("subgoals_t", "total_missing", whole.total_missing, whole.missing_frames.size());
  whole.num_subgoals = whole.total_subgoals;
  whole.num_missing = whole.total_missing;
}

void finish_join(uvd::task_list_t& whole) {
  check_total("task_list_t", "total_tasks", whole.total_tasks, whole.tasks.size());
  whole.num_tasks = whole.total_tasks;
}

}  // namespace

std::vector<uvd::subgoals_t> split_pages(const uvd::subgoals_t& list, std::size_t max_bytes) {
  uvd::subgoals_t empty = list;
  clear_items(empty);
  empty.total_subgoals = static_cast<int>(list.subgoals.size());
  empty.total_missing = static_cast<int>(list.missing_frames.size());
  Pager<uvd::subgoals_t> pager(empty, max_bytes);
  for (std::size_t k = 0; k < list.subgoals.size(); ++k) {
    const std::size_t bytes = 3 * kIntBytes + list.embeddings[k].size() * sizeof(float) +
                              static_cast<std::size_t>(list.thumbnails[k]._getEncodedSizeNoHash());
    uvd::subgoals_t& page = pager.page_for(bytes);
    page.subgoals.push_back(list.subgoals[k]);
    page.subgoal_frames.push_back(list.subgoal_frames[k]);
    page.budgets.push_back(list.budgets[k]);
    page.embeddings.push_back(list.embeddings[k]);
    page.thumbnails.push_back(list.thumbnails[k]);
    ++page.num_subgoals;
  }
  for (const int frame : list.missing_frames) {
    uvd::subgoals_t& page = pager.page_for(kIntBytes);
    page.missing_frames.push_back(frame);
    ++page.num_missing;
  }
  return pager.finish();
}

std::vector<uvd::task_list_t> split_pages(const uvd::task_list_t& list, std::size_t max_bytes) {
  uvd::task_list_t empty = list;
  clear_items(empty);
  empty.total_tasks = static_cast<int>(list.tasks.size());
  Pager<uvd::task_list_t> pager(empty, max_bytes);
  for (const uvd::task_info_t& task : list.tasks) {
    uvd::task_list_t& page = pager.page_for(static_cast<std::size_t>(task._getEncodedSizeNoHash()));
    page.tasks.push_back(task);
    ++page.num_tasks;
  }
  return pager.finish();
}

template <typename Message>
std::optional<Message> PageJoiner<Message>::add(const Message& page) {
  const std::string key = list_key(page);
  auto it = partial_.begin();
  while (it != partial_.end() && it->key != key) ++it;
  if (it == partial_.end()) {
    if (page.num_pages == 1) {
      Message whole = page;
      finish_join(whole);
      return whole;
    }
    if (!partial_.empty() && partial_.size() >= max_partial_) drop_oldest();
    partial_.push_back(Partial{key, {}, 0});
    it = std::prev(partial_.end());
  }
  const std::size_t bytes = static_cast<std::size_t>(page.getEncodedSize());
  if (it->pages.emplace(page.page, page).second) {
    it->bytes += bytes;
    bytes_ += bytes;
  }
  if (it->pages.size() < static_cast<std::size_t>(page.num_pages)) {
    // Over the budget: the oldest lists go first, this one last.
    while (bytes_ > max_bytes_) drop_oldest();
    return std::nullopt;
  }

  const std::map<int, Message> pages = std::move(it->pages);
  bytes_ -= it->bytes;
  partial_.erase(it);
  Message whole = pages.begin()->second;
  clear_items(whole);
  for (const auto& [index, p] : pages) append_items(whole, p);
  whole.page = 0;
  whole.num_pages = 1;
  finish_join(whole);
  return whole;
}

template <typename Message>
void PageJoiner<Message>::drop_oldest() {
  bytes_ -= partial_.front().bytes;
  partial_.pop_front();
}

template class PageJoiner<uvd::subgoals_t>;
template class PageJoiner<uvd::task_list_t>;

}  // namespace uvd::proto
