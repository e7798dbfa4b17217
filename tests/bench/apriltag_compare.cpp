// apriltag_compare [FRAMES] [REPEATS]: arreg against AprilTag 3 on frames of the same scene, in one process.
//
// Each scene is one plate seen by the 640x480 camera of tests/data/camera_default.json (fx 800, fy 780, no
// distortion) at a seeded pose (400..1200 mm, tilt up to 40 deg, any roll). The plate is the sim's default target
// plate (sim::makePlate: pattern A's five white CCCs, ring 6/12 mm, on a 232 x 172 mm white plate); the AprilTag
// frame shows the same plate at the same pose with the CCCs replaced by a tag36h11 (id 0) whose black square is
// 150 mm a side: the area of the CCCs' own footprint (184 x 124 mm between the rings' outer edges). Both frames are
// painted by the same planar renderer (tests/support/ccc_painter.hpp paintPlanar over sim::plateAlbedoAt and the
// tag's bit image), 3x3 supersampling, sensor noise sigma 2, on the sim's background albedo.
//
// Timed (this thread's CPU time, so other processes on a shared machine do not count), median of REPEATS per frame: arreg's FrontEnd::run + runTargetPipeline (recognition + pose), and
// AprilTag's apriltag_detector_detect (tag36h11, quad_decimate 2, one thread) alone and with estimate_tag_pose.
// Both results are checked against the truth (arreg: pattern A found, distance within 1 %; AprilTag: id 0, centre
// within 1 px, distance within 1 %), so the comparison is between detectors that both work; the exit code is 1 if
// either missed a frame. Host benchmark (double, heap); built only when libapriltag-dev is installed.
// the firmware headers first: core/fixed_eigen.hpp must precede any Eigen header
#include "app/target_pipeline.hpp"
#include "ccc_painter.hpp"
#include "frontend/front_end.hpp"
#include "pose_reference.hpp"
#include "sim/scene.hpp"
#include "sim/target_model.hpp"
#include "synth_target.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/tag36h11.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

namespace arreg {
namespace {

constexpr double kTagBlackMm = 150.0;

struct Truth {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;  ///< plate origin in the camera frame, mm
};

Truth randomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> dist(400, 1200), tilt(-40, 40), roll(-180, 180), off(-0.15, 0.15);
  const double d = dist(rng), deg = 3.14159265358979323846 / 180;
  Truth p;
  p.R = (Eigen::AngleAxisd(roll(rng) * deg, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(tilt(rng) * deg, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(tilt(rng) * deg, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
  p.t = Eigen::Vector3d(off(rng) * d, off(rng) * d, d);
  return p;
}

/// Pixel -> plate point (mm) for a plane z = 0 at `p` seen by `cam`: the inverse of K [r1 r2 t], row-major.
std::array<double, 9> inverseHomography(const test::DCamera& cam, const Truth& p) {
  Eigen::Matrix3d K;
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  Eigen::Matrix3d H;
  H.col(0) = p.R.col(0);
  H.col(1) = p.R.col(1);
  H.col(2) = p.t;
  const Eigen::Matrix3d inv = (K * H).inverse();
  std::array<double, 9> out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[std::size_t(r * 3 + c)] = inv(r, c);
  return out;
}

struct Scene {
  sim::Plate plate = sim::makePlate(sim::defaultTarget(), 0, sim::Pose{});
  sim::PlateRect rect = sim::plateRect(plate);
  sim::Albedos albedos;
  image_u8_t* tagBits = nullptr;  ///< tag36h11 id 0, 10 x 10 cells (the 8 x 8 black-bordered square plus white)
  int blackCells = 8;             ///< cells across the black square (the family's width_at_border)
  explicit Scene(apriltag_family_t* family)
      : tagBits(apriltag_to_image(family, 0)), blackCells(family->width_at_border) {}
  // Debian's libapriltag exports only the detector API (no image_u8_destroy): the image is one malloc'd struct
  // and its buffer
  ~Scene() {
    std::free(tagBits->buf);
    std::free(tagBits);
  }

  double cccAlbedo(double x, double y) const {
    const auto a = sim::plateAlbedoAt(plate, rect, Eigen::Vector2d(x, y), albedos);
    return a ? *a : -1.0;
  }
  double tagAlbedo(double x, double y) const {
    if (x < rect.minMm.x() || y < rect.minMm.y() || x >= rect.maxMm.x() || y >= rect.maxMm.y()) return -1.0;
    const double cell = kTagBlackMm / blackCells, half = cell * tagBits->width / 2;
    if (x < -half || y < -half || x >= half || y >= half) return albedos.white;
    const int cx = int((x + half) / cell), cy = int((y + half) / cell);
    return tagBits->buf[cy * tagBits->stride + cx] > 127 ? albedos.white : albedos.black;
  }
};

/// This thread's CPU time, us: on a shared machine wall time also counts the other processes' turns.
double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) / 1e3;
}

template <typename F>
double medianUs(int repeats, F&& body) {
  std::vector<double> us;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = threadCpuUs();
    body();
    us.push_back(threadCpuUs() - t0);
  }
  std::sort(us.begin(), us.end());
  return us[us.size() / 2];
}

struct Arreg {
  frontend::FrontEnd frontEnd;
  TargetModel model;
  CameraIntrinsics camera = test::DCamera{}.toFixed();
  target::Recogniser recogniser;
  pose::PoseEstimator estimator;
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  StaticVector<pose::TargetPose, limits::kMaxTargetPoses> poses;
  Arreg() { test::fillDefaultModel(model); }
  void run(const test::TestImage& img) {
    frontend::FrontEndStats stats;
    app::TargetPipelineReport report;
    (void)frontEnd.run(img.cview(), CccGeometry{}, cccs, stats);
    (void)app::runTargetPipeline(cccs, model, camera, recogniser, estimator, matches, poses, report);
  }
};

/// AprilTag's detection of tag 0 and its pose distance (mm), or false.
bool aprilFound(const zarray_t* dets, const test::DCamera& cam, const Truth& truth, double& distMm, double& centrePx) {
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(dets, i, &det);
    if (det->id != 0) continue;
    const Eigen::Vector3d c = truth.t;  // the tag centre is the plate origin
    centrePx = std::hypot(det->c[0] - (cam.fx * c.x() / c.z() + cam.cx), det->c[1] - (cam.fy * c.y() / c.z() + cam.cy));
    apriltag_detection_info_t info{det, kTagBlackMm / 1000.0, cam.fx, cam.fy, cam.cx, cam.cy};
    apriltag_pose_t pose;
    estimate_tag_pose(&info, &pose);
    distMm = 1000.0 * std::hypot(MATD_EL(pose.t, 0, 0), MATD_EL(pose.t, 1, 0), MATD_EL(pose.t, 2, 0));
    std::free(pose.R);  // matd_create allocates a matrix as one block; matd_destroy is not exported
    std::free(pose.t);
    return true;
  }
  return false;
}

int run(int frames, int repeats) {
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 2.0f;
  detector->nthreads = 1;
  auto arreg = std::make_unique<Arreg>();
  const Scene scene(family);
  const test::DCamera cam;
  std::mt19937_64 rng(20261214);
  test::PaintOptions paint;
  paint.background = scene.albedos.background;
  paint.supersample = 3;
  paint.noiseSigma = 2.0;
  std::vector<double> arregUs, aprilUs, aprilPoseUs;
  int misses = 0;
  std::printf("frame  distance_mm  arreg_us  apriltag_us  apriltag+pose_us  ratio  arreg_ok  apriltag_ok\n");
  for (int f = 0; f < frames; ++f) {
    const Truth truth = randomPose(rng);
    const auto hInv = inverseHomography(cam, truth);
    paint.seed = uint32_t(f + 1);
    const test::TestImage ccc = test::paintPlanar(
        640, 480, hInv, [&](double x, double y) { return scene.cccAlbedo(x, y); }, paint);
    const test::TestImage tag = test::paintPlanar(
        640, 480, hInv, [&](double x, double y) { return scene.tagAlbedo(x, y); }, paint);
    std::vector<uint8_t> tagPixels = tag.pixels;
    image_u8_t imView{640, 480, 640, tagPixels.data()};
    image_u8_t* im = &imView;

    const double a = medianUs(repeats, [&] { arreg->run(ccc); });
    const bool arregOk = !arreg->poses.empty() && arreg->poses[0].patternIndex == 0 &&
                         std::abs(test::translationOf(arreg->poses[0]).norm() - truth.t.norm()) < 0.01 * truth.t.norm();
    const double t = medianUs(repeats, [&] { apriltag_detections_destroy(apriltag_detector_detect(detector, im)); });
    double distMm = 0, centrePx = 1e9;
    bool aprilOk = false;
    const double tp = medianUs(repeats, [&] {
      zarray_t* dets = apriltag_detector_detect(detector, im);
      aprilOk = aprilFound(dets, cam, truth, distMm, centrePx) && centrePx < 1.0 &&
                std::abs(distMm - truth.t.norm()) < 0.01 * truth.t.norm();
      apriltag_detections_destroy(dets);
    });
    misses += (arregOk ? 0 : 1) + (aprilOk ? 0 : 1);
    arregUs.push_back(a), aprilUs.push_back(t), aprilPoseUs.push_back(tp);
    std::printf("%5d  %11.0f  %8.1f  %11.1f  %16.1f  %5.1f  %8s  %11s\n", f, truth.t.norm(), a, t, tp, t / a,
                arregOk ? "yes" : "NO", aprilOk ? "yes" : "NO");
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "median over %d frames: arreg detect + pose %.1f us, AprilTag 3 (tag36h11, decimate 2) %.1f us, with "
      "pose %.1f us: AprilTag / arreg = %.1f (%.1f with pose)\n",
      frames, median(arregUs), median(aprilUs), median(aprilPoseUs), median(aprilUs) / median(arregUs),
      median(aprilPoseUs) / median(arregUs));
  if (misses > 0) std::printf("%d detections missed or wrong: the comparison is not like for like\n", misses);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return misses > 0 ? 1 : 0;
}

}  // namespace
}  // namespace arreg

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 12;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 21;
  return arreg::run(frames, repeats);
}
