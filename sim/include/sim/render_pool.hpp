#pragma once
/// @file render_pool.hpp
/// Renders a session's camera frames ahead of the consumer on worker threads (host only; threads never appear in
/// firmware/). Frame k goes to slot k % slots; a worker renders the lowest frame whose slot is free. Each slot's
/// image is sized once at construction, so acquire()/release() on the consumer's thread never allocate.
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "sim/image.hpp"
#include "sim/session_model.hpp"

namespace arreg::sim {

class RenderPool {
 public:
  /// `threads` >= 1 workers, `slots` >= 1 frames buffered. Workers start at construction.
  RenderPool(const SessionModel& model, int threads, int slots);
  ~RenderPool();
  RenderPool(const RenderPool&) = delete;
  RenderPool& operator=(const RenderPool&) = delete;

  int frameCount() const { return frameCount_; }
  /// Blocks until frame k is rendered and returns its image (valid until release(k)); nullptr when k is past the
  /// end. Frames must be acquired in increasing order, each released before the one `slots` later is acquired.
  const Image* acquire(int k);
  void release(int k);

 private:
  struct Slot {
    int frame = -1;  ///< frame held or being rendered; -1 = free
    bool ready = false;
    Image image;
  };
  void work();

  const SessionModel& model_;
  int frameCount_;
  std::vector<Slot> slots_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int nextToRender_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace arreg::sim
