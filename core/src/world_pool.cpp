#include "fingerforge/world_pool.hpp"

namespace ff {

WorldPool::Lease WorldPool::take() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      std::unique_ptr<World> w = std::move(free_.back());
      free_.pop_back();
      return Lease(*this, std::move(w));
    }
  }
  // made outside the lock: building a world (a Simbody system) takes a millisecond
  std::unique_ptr<World> w = model_->make_world();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++made_;
  }
  return Lease(*this, std::move(w));
}

std::size_t WorldPool::worlds_made() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return made_;
}

void WorldPool::give_back(std::unique_ptr<World> w) {
  if (!keep_) return;  // dropped here
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(w));
}

}  // namespace ff
