#include "sim/render_pool.hpp"

namespace arreg::sim {

RenderPool::RenderPool(const SessionModel& model, int threads, int slots)
    : model_(model), frameCount_(model.scenario().frameCount()), slots_(std::size_t(slots < 1 ? 1 : slots)) {
  const CameraModel& cam = model.scenario().camera;
  for (Slot& s : slots_) {
    s.image.width = cam.width;
    s.image.height = cam.height;
    s.image.pixels.assign(std::size_t(cam.width) * std::size_t(cam.height), 0);
  }
  for (int i = 0; i < (threads < 1 ? 1 : threads); ++i) workers_.emplace_back([this] { work(); });
}

RenderPool::~RenderPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void RenderPool::work() {
  LinearCache cache;
  for (;;) {
    int k = -1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] {
        return stopping_ ||
               (nextToRender_ < frameCount_ && slots_[std::size_t(nextToRender_) % slots_.size()].frame < 0);
      });
      if (stopping_) return;
      k = nextToRender_++;
      Slot& s = slots_[std::size_t(k) % slots_.size()];
      s.frame = k;
      s.ready = false;
    }
    const Image img = model_.renderImage(k, cache);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Slot& s = slots_[std::size_t(k) % slots_.size()];
      std::copy(img.pixels.begin(), img.pixels.end(), s.image.pixels.begin());
      s.ready = true;
    }
    changed_.notify_all();
  }
}

const Image* RenderPool::acquire(int k) {
  if (k < 0 || k >= frameCount_) return nullptr;
  std::unique_lock<std::mutex> lock(mutex_);
  Slot& s = slots_[std::size_t(k) % slots_.size()];
  changed_.wait(lock, [&] { return s.frame == k && s.ready; });
  return &s.image;
}

void RenderPool::release(int k) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Slot& s = slots_[std::size_t(k) % slots_.size()];
    if (s.frame == k) {
      s.frame = -1;
      s.ready = false;
    }
  }
  changed_.notify_all();
}

}  // namespace arreg::sim
