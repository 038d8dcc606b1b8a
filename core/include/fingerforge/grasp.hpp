// Grasp simulation in core, identical for every engine: the compiled model of a scenario with
// a finger pair and the grasp protocol (settle → place → approach → close → rest → lift → hold →
// classify); the record each grasp yields is grasp_record.hpp.
#pragma once
#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/grasp_record.hpp"
#include "fingerforge/world_pool.hpp"
#include "fingerforge/sdk/engine.hpp"
#include "fingerforge/fingers.hpp"
#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"
#include "fingerforge/solid_field.hpp"

namespace ff {

/// The scenario compiled once with a finger pair: meshes, mass properties, contact fields.
struct GraspModel {
  Scenario scenario;
  TriMesh object;
  MassProperties object_mass;
  std::shared_ptr<const SolidField> object_field, fixture_field;  ///< fixture: null on the ground plane
  FingerPair fingers;
  TriMesh base_mesh;  ///< the gripper body, in its own frame
  std::shared_ptr<const SolidField> left_field, right_field, base_field;
  double finger_reach_m = 0;  ///< longest finger: mount plane to tips
  /// TCP to the left/right finger frames when open, and to the base frame.
  Pose X_TFl_open, X_TFr_open, X_TG;
};

GraspModel compile_model(const Scenario& s, FingerPair fingers, const TriMesh* object_mesh = nullptr);

/// How a GraspSimulator gets the world of each grasp. Both give the same numbers (World::reset).
enum class WorldReuse {
  Pooled,         ///< each thread reuses one world of the compiled model, reset per grasp (the default)
  FreshPerGrasp,  ///< a new world of the compiled model per grasp (for tests and the bench)
};

/// Runs grasps of one model on one engine. Thread-safe: run() may be called concurrently.
/// The engine compiles two models once (the object settling on its fixture; the whole grasp),
/// on first use.
class GraspSimulator {
 public:
  GraspSimulator(const Engine& engine, std::shared_ptr<const GraspModel> model, std::map<std::string, std::string> settings,
                 WorldReuse reuse = WorldReuse::Pooled);

  /// Object pose after settling on the fixture (computed on first use, then cached).
  Pose settled_object_pose() const;
  /// Object in the TCP frame after the nominal grasp: the pose Eq. 2 compares against.
  /// Computed on first use; std::nullopt when the nominal grasp itself fails.
  std::optional<Pose> expected_pose() const;
  const GraspRecord& nominal_record() const;

  /// Simulates one grasp (TCP pose in the object frame). Never throws for physics trouble:
  /// an engine exception or an exploding world is a `failure: simulation` record.
  GraspRecord run(const Pose& X_OT, const FrameSink& sink = {}) const;
  /// Simulates many grasps on `threads` threads (0: all cores); records in input order and
  /// identical for any thread count.
  std::vector<GraspRecord> run_batch(const std::vector<Pose>& grasps, int threads,
                                     const std::function<void(std::size_t done)>& progress = {}) const;

  const GraspModel& model() const { return *model_; }
  /// Engine worlds made for grasps so far (with WorldReuse::Pooled at most one per thread that ran
  /// grasps, unless a grasp's engine threw).
  std::size_t grasp_worlds_made() const;

 private:
  std::uint64_t batch_fingerprint(const std::vector<Pose>& grasps) const;
  std::vector<GraspRecord> run_batch_with_nominal(const std::vector<Pose>& grasps, int threads,
                                                  const std::function<void(std::size_t done)>& progress) const;
  void keep_nominal(GraspRecord r) const;  ///< the nominal grasp's record as the reference
  GraspRecord simulate(const Pose& X_OT, const std::optional<Pose>& expected, const FrameSink& sink) const;
  ModelDesc world_desc(const Pose& X_WO, const std::optional<Pose>& X_WT) const;
  /// Every body's pose, by id, with the gripper at X_WT (none: the settling world's bodies).
  std::vector<Pose> body_poses(const Pose& X_WO, const std::optional<Pose>& X_WT) const;
  /// The engine's two models, compiled on first use (a bad setting throws InputError).
  void compile_engine_models() const;

  const Engine& engine_;
  std::shared_ptr<const GraspModel> model_;
  std::map<std::string, std::string> settings_;
  WorldReuse reuse_;
  mutable std::once_flag compile_once_;
  mutable std::shared_ptr<const Model> settle_model_;
  mutable std::unique_ptr<WorldPool> grasp_worlds_;
  mutable std::once_flag settle_once_, nominal_once_;
  mutable Pose X_WO_settled_ = Pose::Identity();
  mutable GraspRecord nominal_;
  mutable std::optional<Pose> expected_;
  mutable std::atomic<bool> nominal_once_done_{false};  ///< set inside the call_once
};

/// A grasp offset in the TCP frame: translation (m) and rotation vector (rad), composed on
/// the nominal grasp as X_OT · X_offset.
Pose offset_pose(const Vec3& p_m, const Vec3& rotvec_rad);

}  // namespace ff
