// BucketQueue: the order in which render threads take buckets. Every forward of a piece or a
// grid goes to a bucket right of or below its sender (same column or row included), so bucket
// (x, y) may start once (x - 1, y) and (x, y - 1) are done: by then every bucket up and to the
// left of it is done, and its inputs are complete. A thread takes the ready bucket on the
// earliest anti-diagonal (x + y; ties: the upper one), so the finished region grows as a
// staircase around the diagonal and the grids waiting for later buckets stay those of about one
// diagonal — without the barrier at the end of each diagonal, where threads used to wait for the
// slowest bucket of the wave. Inputs are sorted by piece key, so the image does not depend on
// which thread takes what.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <queue>
#include <vector>

namespace dice::detail {

class BucketQueue {
 public:
  BucketQueue(int nbx, int nby) : nbx_(nbx), nby_(nby), remaining_(nbx * nby) {
    waiting_.resize(size_t(nbx) * size_t(nby));
    for (int by = 0; by < nby; ++by)
      for (int bx = 0; bx < nbx; ++bx) waiting_[size_t(by * nbx + bx)] = (bx > 0) + (by > 0);
    if (remaining_ > 0) ready_.push(key(0));
  }

  // The next bucket (row-major index) to process; blocks while none is ready but some are
  // still running. False when every bucket is done.
  bool next(int& bucket) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return !ready_.empty() || remaining_ == 0; });
    if (ready_.empty()) return false;
    bucket = int(ready_.top() & 0xffffffffu);
    ready_.pop();
    return true;
  }

  // Marks a bucket done, making its right and lower neighbours ready when they wait for no
  // other bucket.
  void finish(int bucket) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const int bx = bucket % nbx_, by = bucket / nbx_;
      if (bx + 1 < nbx_ && --waiting_[size_t(bucket + 1)] == 0) ready_.push(key(bucket + 1));
      if (by + 1 < nby_ && --waiting_[size_t(bucket + nbx_)] == 0) ready_.push(key(bucket + nbx_));
      --remaining_;
    }
    cv_.notify_all();
  }

 private:
  // Min-heap key: (diagonal, row, bucket); the bucket index in the low 32 bits.
  std::uint64_t key(int bucket) const {
    const int bx = bucket % nbx_, by = bucket / nbx_;
    return (std::uint64_t(bx + by) << 48) | (std::uint64_t(by) << 32) | std::uint64_t(bucket);
  }
  int nbx_, nby_;
  int remaining_;
  std::vector<int> waiting_;
  std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> ready_;
  std::mutex mutex_;
  std::condition_variable cv_;
};

}  // namespace dice::detail
