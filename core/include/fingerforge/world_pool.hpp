// Worlds of one compiled engine model, kept for the next grasp (issue 18 item 3: compile once,
// step cheaply). A batch's worker takes a world, resets it to its grasp's start and gives it back
// when the grasp ends, so each thread reuses one world across the batch instead of building one
// per grasp. Reuse cannot change a number: World::reset() starts a world over bit for bit
// (sdk/engine.hpp), which tests/physics check on every engine and the grasp tests check on
// whole batches. A world whose grasp ended in an engine exception is dropped, not reused: the
// engine may have been stopped half-way through a step; so is one that exploded (a NaN pose, a
// time-out). A grasp that ended in a collision or a drop leaves an ordinary state: reused.
#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "fingerforge/sdk/engine.hpp"

namespace ff {

class WorldPool {
 public:
  /// keep = false: worlds given back are dropped, so every grasp gets a new one (the reference
  /// reuse is checked against).
  explicit WorldPool(std::shared_ptr<const Model> model, bool keep = true) : model_(std::move(model)), keep_(keep) {}
  WorldPool(const WorldPool&) = delete;
  WorldPool& operator=(const WorldPool&) = delete;

  /// One world, held by one thread until the lease ends; given back then unless discarded.
  class Lease {
   public:
    Lease(WorldPool& pool, std::unique_ptr<World> w) : pool_(&pool), w_(std::move(w)) {}
    Lease(Lease&&) = default;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (w_) pool_->give_back(std::move(w_));
    }
    World& operator*() const { return *w_; }
    World* operator->() const { return w_.get(); }
    /// Not back into the pool: the world is in a state reset() need not handle.
    void discard() { w_.reset(); }

   private:
    WorldPool* pool_;
    std::unique_ptr<World> w_;
  };

  /// A kept world, or a new one of the model; reset it before stepping.
  Lease take();
  /// Worlds this pool has made (a batch on n threads makes at most n, and more only after
  /// discarded ones).
  std::size_t worlds_made() const;
  const Model& model() const { return *model_; }

 private:
  void give_back(std::unique_ptr<World> w);

  std::shared_ptr<const Model> model_;
  const bool keep_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<World>> free_;
  std::size_t made_ = 0;
};

}  // namespace ff
