#pragma once
/// @file Work on worker threads, each result taken in order on the calling thread as soon as
/// it is ready: the environments' physics runs while the caller renders those already stepped.

#include <functional>

namespace uvd::policy {

/// Runs work(k) for k = 0..n-1 on `threads` worker threads (each takes the next k) and then(k)
/// on the calling thread in order of k, as soon as work(k) returned. With threads 0 the caller
/// runs work(k), then(k) in turn. An exception of work(k) is rethrown before then(k); the
/// workers are joined before it leaves.
void run_ordered_pipeline(int n, int threads, const std::function<void(int)>& work,
                          const std::function<void(int)>& then);

}  // namespace uvd::policy
