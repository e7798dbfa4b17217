// arreg-render: writes N seeded synthetic frames (PGM, optionally PNG) and truth.jsonl into a directory.
// Host tool for README sample frames and golden frames; not part of any firmware build.
#include "cli_args/cli_args.hpp"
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

constexpr const char kProgram[] = "arreg-render";

constexpr const char kUsage[] =
    "usage: arreg-render --out DIR --count N --seed S [--noise 3] [--blur 0.8] [--clutter 10]\n"
    "                    [--pattern A|B|both|none] [--black] [--png] [--gradient 0] [--supersample 4]\n"
    "       arreg-render --help\n"
    "Writes N seeded synthetic frames (DIR/frame_NNNN.pgm, .png with --png) and their truth (DIR/truth.jsonl).\n"
    "  --count 1..100000, --noise and --blur >= 0 (grey levels, px), --clutter 0..1000, --gradient >= 0,\n"
    "  --supersample 1..16. Exit status: 0 ok, 1 a frame failed, 2 usage error.\n";

enum class Parse : int { kRun, kHelp, kError };

Parse parseArgs(int argc, char** argv, Args& a) {
  namespace ca = arreg::cli_args;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool hasValue = i + 1 < argc;
    long long n = 0;
    bool ok = true;
    if (k == "--help" || k == "-h") {
      return Parse::kHelp;
    } else if (k == "--black") {
      a.black = true;
    } else if (k == "--png") {
      a.png = true;
    } else if (k != "--out" && k != "--count" && k != "--seed" && k != "--noise" && k != "--blur" && k != "--clutter" &&
               k != "--pattern" && k != "--gradient" && k != "--supersample") {
      std::fprintf(stderr, "%s: unknown option '%s'\n", kProgram, k.c_str());
      return Parse::kError;
    } else if (!hasValue) {
      ca::missingValue(kProgram, k.c_str());
      return Parse::kError;
    } else if (k == "--out") {
      a.outDir = argv[++i];
    } else if (k == "--count") {
      ok = ca::parseInt(kProgram, "--count", argv[++i], 1, 100000, "expected a count in 1..100000", n);
      a.count = int(n);
    } else if (k == "--seed") {
      ok = ca::parseU64(kProgram, "--seed", argv[++i], "expected a whole number >= 0", a.seed);
    } else if (k == "--noise") {
      ok =
          ca::parseDouble(kProgram, "--noise", argv[++i], 0.0, false, 255.0, "expected grey levels in 0..255", a.noise);
    } else if (k == "--blur") {
      ok = ca::parseDouble(kProgram, "--blur", argv[++i], 0.0, false, 100.0, "expected pixels in 0..100", a.blur);
    } else if (k == "--clutter") {
      ok = ca::parseInt(kProgram, "--clutter", argv[++i], 0, 1000, "expected a count in 0..1000", n);
      a.clutter = int(n);
    } else if (k == "--pattern") {
      a.pattern = argv[++i];
      if (a.pattern != "A" && a.pattern != "B" && a.pattern != "both" && a.pattern != "none")
        ok = ca::reject(kProgram, "--pattern", "expected A, B, both or none", a.pattern.c_str());
    } else if (k == "--gradient") {
      ok = ca::parseDouble(kProgram, "--gradient", argv[++i], 0.0, false, 1e6, "expected a number >= 0", a.gradient);
    } else {
      ok = ca::parseInt(kProgram, "--supersample", argv[++i], 1, 16, "expected a factor in 1..16", n);
      a.supersample = int(n);
    }
    if (!ok) return Parse::kError;
  }
  if (a.outDir.empty()) {
    std::fprintf(stderr, "%s: --out DIR is required\n", kProgram);
    return Parse::kError;
  }
  return Parse::kRun;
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
  switch (parseArgs(argc, argv, args)) {
    case Parse::kHelp: std::fputs(kUsage, stdout); return 0;
    case Parse::kError: std::fprintf(stderr, "try %s --help\n", kProgram); return arreg::cli_args::kExitUsage;
    case Parse::kRun: break;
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
