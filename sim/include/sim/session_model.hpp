#pragma once
/// @file session_model.hpp
/// The world of a scenario at any time: poses of the head, the PC and its parts; the scene the renderer draws; the
/// ground truth a session is scored against. Host only, double precision, deterministic.
#include <cstdint>
#include <vector>

#include "sim/clutter.hpp"
#include "sim/render.hpp"
#include "sim/scenario.hpp"

namespace arreg::sim {

/// Ground truth of one scenario object at one time.
struct ObjectTruth {
  bool visible = false;      ///< the plate is in the scene (cover not yet removed, interior exposed, ...)
  Pose cameraFromObject;     ///< camera_T_object
  bool fullyInView = false;  ///< all five pattern CCCs inside the frame, in front, and not hidden by another plate
};

struct FrameTruth {
  double tS = 0.0;
  std::vector<ObjectTruth> objects;  ///< one per Scenario::objects
  bool still = false;                ///< head, PC and objects motionless from tS - stillWindowS to stillUntilS
};

/// The noise-free linear image of the last frame a worker rendered, with the scene it shows. While head, PC and
/// parts hold still, consecutive frames differ only in their noise, so the expensive part is reused.
struct LinearCache {
  bool valid = false;
  std::vector<int> objects;    ///< object index of each plate
  std::vector<Pose> poses;     ///< each plate's pose
  std::vector<double> linear;  ///< albedo x illumination, blurred (before exposure and noise)
};

class SessionModel {
 public:
  explicit SessionModel(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  /// camera_T_object = inverse(world_T_camera) * world_T_pc * pc_T_object at tS.
  Pose cameraFromObject(std::size_t object, double tS) const;
  bool visible(std::size_t object, double tS) const;
  /// The scene at tS; `plateObject` (optional) receives the object index of each plate.
  Scene sceneAt(double tS, std::vector<int>* plateObject = nullptr) const;
  /// Renders camera frame k (noise seeded from the scenario seed and k). Thread-safe (const, no shared state).
  RenderResult renderFrame(int k) const;
  /// The image of renderFrame(k), bit for bit, reusing `cache` when the scene equals the cached one (exact pose
  /// equality), and skipping the ground truth. One cache per thread.
  Image renderImage(int k, LinearCache& cache) const;
  /// The noise seed of frame k.
  std::uint64_t noiseSeed(int k) const;
  /// Truth at tS; `still` covers [tS - stillWindowS, max(tS, stillUntilS)] (pass the display time, so a frame
  /// whose image is shown after motion began does not count as still).
  FrameTruth truthAt(double tS, double stillUntilS = 0.0) const;
  bool stillAt(double tS, double untilS = 0.0) const;

 private:
  bool occluded(const Scene& scene, int plate, const Eigen::Vector3d& pointCam) const;

  Scenario scenario_;
  std::vector<ClutterShape> clutter_;
};

}  // namespace arreg::sim
