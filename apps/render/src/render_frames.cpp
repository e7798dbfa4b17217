// arreg-render: writes N seeded synthetic frames (PGM, optionally PNG) and truth.jsonl into a directory.
// Host tool for README sample frames and golden frames; not part of any firmware build.
#include "sim/image_io.hpp"
#include "sim/render.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using namespace arreg::sim;

struct Args {
  std::string outDir;
  int count = 1;
  std::uint64_t seed = 1;
  double noise = 3.0;
  double blur = 0.8;
  int clutter = 10;
  std::string pattern = "A";
  bool black = false;
  bool png = false;
  double gradient = 0.0;
  int supersample = 4;
};

void usage() {
  std::cerr << "usage: arreg-render --out DIR --count N --seed S [--noise 3] [--blur 0.8] [--clutter 10]\n"
               "                    [--pattern A|B|both|none] [--black] [--png] [--gradient 0] [--supersample 4]\n";
}

bool parseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool hasValue = i + 1 < argc;
    if (k == "--black") {
      a.black = true;
    } else if (k == "--png") {
      a.png = true;
    } else if (!hasValue) {
      return false;
    } else if (k == "--out") {
      a.outDir = argv[++i];
    } else if (k == "--count") {
      a.count = std::atoi(argv[++i]);
    } else if (k == "--seed") {
      a.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (k == "--noise") {
      a.noise = std::atof(argv[++i]);
    } else if (k == "--blur") {
      a.blur = std::atof(argv[++i]);
    } else if (k == "--clutter") {
      a.clutter = std::atoi(argv[++i]);
    } else if (k == "--pattern") {
      a.pattern = argv[++i];
    } else if (k == "--gradient") {
      a.gradient = std::atof(argv[++i]);
    } else if (k == "--supersample") {
      a.supersample = std::atoi(argv[++i]);
    } else {
      return false;
    }
  }
  return !a.outDir.empty() && a.count > 0 &&
         (a.pattern == "A" || a.pattern == "B" || a.pattern == "both" || a.pattern == "none");
}

bool boxesOverlap(const BoxPx& a, const BoxPx& b) {
  return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() && b.min.y() <= a.max.y();
}

/// Places the requested plates with non-overlapping footprints; false if the pose sampler gives up.
bool placePlates(const CameraModel& cam, const Target& target, const Args& a, Rng& rng, Scene& scene) {
  std::vector<std::size_t> patterns;
  if (a.pattern == "A" || a.pattern == "both") patterns.push_back(0);
  if (a.pattern == "B" || a.pattern == "both") patterns.push_back(1);
  for (int attempt = 0; attempt < 100; ++attempt) {
    scene.plates.clear();
    bool ok = true;
    for (std::size_t p : patterns) {
      Plate plate = makePlate(target, p, Pose{});
      const auto pose = randomPose(cam, cccOutlineMm(plate, 32), PoseRanges{}, rng);
      if (!pose) return false;
      plate.pose = *pose;
      for (const auto& other : scene.plates) {
        ok = ok && !boxesOverlap(plateFootprintPx(cam, plate), plateFootprintPx(cam, other));
      }
      scene.plates.push_back(plate);
    }
    if (ok) return true;
  }
  return false;
}

std::string poseJson(const Pose& p) {
  std::ostringstream o;
  o.precision(12);
  o << "{\"R\":[";
  for (int i = 0; i < 9; ++i) o << (i ? "," : "") << p.R(i / 3, i % 3);
  o << "],\"t\":[" << p.t.x() << "," << p.t.y() << "," << p.t.z() << "]}";
  return o.str();
}

std::string truthJson(const std::string& file, const RenderResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "{\"file\":\"" << file << "\",\"plates\":[";
  for (std::size_t i = 0; i < r.platePoses.size(); ++i) o << (i ? "," : "") << poseJson(r.platePoses[i]);
  o << "],\"cccs\":[";
  for (std::size_t i = 0; i < r.cccs.size(); ++i) {
    const CccTruth& c = r.cccs[i];
    o << (i ? "," : "") << "{\"centrePx\":[" << c.centrePx.x() << "," << c.centrePx.y()
      << "],\"white\":" << (c.white ? "true" : "false") << ",\"outerRadiusPx\":" << c.outerRadiusPx
      << ",\"fullyInFrame\":" << (c.fullyInFrame ? "true" : "false") << ",\"plate\":" << c.plateIndex
      << ",\"point\":" << c.pointIndex << "}";
  }
  o << "]}";
  return o.str();
}

bool renderFrame(const CameraModel& cam, const Args& a, int index, std::ofstream& truth) {
  Target target = defaultTarget();
  if (a.black) target.fiducialsMm = defaultBlackFiducialsMm();
  Rng rng(a.seed * 1000003ULL + static_cast<std::uint64_t>(index));
  Scene scene;
  if (!placePlates(cam, target, a, rng, scene)) return false;
  std::vector<BoxPx> avoid;
  for (const auto& p : scene.plates) avoid.push_back(plateFootprintPx(cam, p));
  ClutterOptions co;
  co.count = a.clutter;
  co.seed = rng.next();
  scene.clutter = makeClutter(cam.width, cam.height, avoid, co);
  scene.texture.amplitude = 0.1;
  scene.texture.seed = rng.next();
  RenderOptions ro;
  ro.supersample = a.supersample;
  ro.blurSigmaPx = a.blur;
  ro.noiseSigma = a.noise;
  ro.noiseSeed = rng.next();
  ro.illumination.gradient = a.gradient;
  ro.illumination.directionDeg = rng.uniform(0.0, 360.0);
  const RenderResult r = render(cam, scene, ro);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d", index);
  const std::string base = (std::filesystem::path(a.outDir) / name).string();
  if (!writePgm(base + ".pgm", r.image) || (a.png && !writePng(base + ".png", r.image))) return false;
  truth << truthJson(std::string(name) + ".pgm", r) << "\n";
  return static_cast<bool>(truth);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parseArgs(argc, argv, args)) {
    usage();
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(args.outDir, ec);
  std::ofstream truth(std::filesystem::path(args.outDir) / "truth.jsonl");
  if (!truth) {
    std::cerr << "arreg-render: cannot write " << args.outDir << "/truth.jsonl\n";
    return 1;
  }
  // The project's default camera (tests/data/camera_default.json): fx 800, fy 780, principal point (320.5, 240.5).
  CameraModel cam;
  cam.fx = 800;
  cam.fy = 780;
  cam.cx = 320.5;
  cam.cy = 240.5;
  for (int i = 0; i < args.count; ++i) {
    if (!renderFrame(cam, args, i, truth)) {
      std::cerr << "arreg-render: frame " << i << " failed (pose sampling or file write)\n";
      return 1;
    }
  }
  return 0;
}
