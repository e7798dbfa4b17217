/// @file hil_session_export.cpp
/// Host tool for the HIL tests: renders a scenario's camera frames and its IMU byte stream to files.
///
///   hil_session_export --scenario FILE --out DIR [--stride K] [--max-frames N]
///
/// Writes, in DIR:
///   frames.raw        the luma of every K-th frame, width*height bytes each, back to back (vivid_feed's input)
///   frames/NNNN.pgm   the same frames as PGM (for `arreg poses`, the host reference)
///   frames.txt        one line per frame: index, scenario frame number, FNV-1a 64 hash of the luma (16 hex digits,
///                     row by row, as the pose line's frame_hash), time s
///   imu.xbus          the Xsens Xbus MTData2 bytes the MTi model (sim/imu_session.hpp) emits over the scenario
///   imu_arrivals.txt  one line per packet of imu.xbus: its sample time on the frame clock, ns, and its byte count
///                     (the time it is in the driver's hands, for replaying the link at frame times)
///   imu_faults.xbus   the same packets with faults: 37 bytes of garbage (with false preambles) after every 50th
///                     packet from 10 on, one flipped byte inside every 50th packet from 25 on
///   camera.json, target.json  the scenario's intrinsics and patterns in io/ formats (tests/data/*.json)
///   summary.json      frame count and size; IMU packet and byte counts of both streams, intact packets in the
///                     faulty one
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "sim/image_io.hpp"
#include "sim/imu_model.hpp"
#include "sim/imu_session.hpp"
#include "sim/rng.hpp"
#include "sim/scenario.hpp"
#include "sim/session_model.hpp"

namespace {

std::uint64_t fnv1a64(const std::vector<std::uint8_t>& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ull;
  return h;
}

struct ImuStreams {
  std::vector<std::uint8_t> clean, faulty;
  std::vector<std::pair<std::uint64_t, std::size_t>> arrivals;  ///< per clean packet: sample time ns, bytes
  int packets = 0, intactInFaulty = 0, garbageBursts = 0, corrupted = 0;
};

ImuStreams makeImu(const arreg::sim::Scenario& sc) {
  using namespace arreg::sim;
  ImuModel model(mtiConfig(sc.imu, sc.seed + 17), headImuTrajectory(sc.head, imuMount(sc.imu)));
  Rng garbage(sc.seed + 23);
  ImuStreams s;
  while (model.config().startTimeS + double(s.packets) / model.config().outputRateHz < sc.durationS) {
    const arreg::sim::ImuPacket packet = model.nextPacket();
    std::vector<std::uint8_t> p = packet.bytes;
    s.arrivals.emplace_back(std::uint64_t(std::llround(packet.measurement.timeS * 1e9)), p.size());
    s.clean.insert(s.clean.end(), p.begin(), p.end());
    if (s.packets % 50 == 25) {
      p[p.size() / 2] ^= 0x5A;  // a payload byte: the checksum fails, the packet is lost, the next one is intact
      ++s.corrupted;
    } else {
      ++s.intactInFaulty;
    }
    s.faulty.insert(s.faulty.end(), p.begin(), p.end());
    if (s.packets % 50 == 10) {
      for (int i = 0; i < 37; ++i) {
        // Every 8th garbage byte is a preamble followed by the bus id, so the parser sees false starts.
        const bool sync = i % 8 == 0 && i + 1 < 37;
        s.faulty.push_back(sync ? 0xFA : std::uint8_t(garbage.uniform() * 256.0));
        if (sync) s.faulty.push_back(0xFF), ++i;
      }
      ++s.garbageBursts;
    }
    ++s.packets;
  }
  return s;
}

bool writeFile(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return bool(f);
}

void writeModels(const arreg::sim::Scenario& sc, const std::filesystem::path& out) {
  const auto& c = sc.camera;
  std::ofstream cam(out / "camera.json");
  cam.precision(17);
  cam << "{\"width\": " << c.width << ", \"height\": " << c.height << ", \"fx\": " << c.fx << ", \"fy\": " << c.fy
      << ", \"cx\": " << c.cx << ", \"cy\": " << c.cy << ", \"k1\": " << c.k1 << ", \"k2\": " << c.k2
      << ", \"p1\": " << c.p1 << ", \"p2\": " << c.p2 << ", \"k3\": " << c.k3 << "}\n";
  std::ofstream t(out / "target.json");
  t.precision(17);
  t << "{\n  \"ccc\": {\"inner_radius_mm\": " << sc.ccc.innerRadiusMm
    << ", \"outer_radius_mm\": " << sc.ccc.outerRadiusMm << "},\n  \"patterns\": [";
  for (std::size_t i = 0; i < sc.patterns.size(); ++i) {
    t << (i ? ",\n" : "\n") << "    {\"id\": \"" << sc.patterns[i].id << "\", \"points_mm\": [";
    for (int k = 0; k < 5; ++k) {
      const auto& p = sc.patterns[i].pointsMm[std::size_t(k)];
      t << (k ? ", " : "") << "[" << p.x() << ", " << p.y() << "]";
    }
    t << "]}";
  }
  t << "\n  ]\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath, outDir;
  int stride = 1, maxFrames = 1 << 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--scenario") scenarioPath = v;
    else if (k == "--out") outDir = v;
    else if (k == "--stride") stride = std::max(1, std::stoi(v));
    else if (k == "--max-frames") maxFrames = std::stoi(v);
    else {
      std::cerr << "hil_session_export: unknown option " << k << "\n";
      return 2;
    }
  }
  if (scenarioPath.empty() || outDir.empty()) {
    std::cerr << "usage: hil_session_export --scenario FILE --out DIR [--stride K] [--max-frames N]\n";
    return 2;
  }
  arreg::sim::Scenario sc;
  std::string error;
  if (!arreg::sim::loadScenario(scenarioPath, sc, error)) {
    std::cerr << "hil_session_export: " << scenarioPath << ": " << error << "\n";
    return 2;
  }
  const std::filesystem::path out(outDir);
  std::filesystem::create_directories(out / "frames");
  arreg::sim::SessionModel world(sc);
  arreg::sim::LinearCache cache;
  std::ofstream raw(out / "frames.raw", std::ios::binary), list(out / "frames.txt");
  int n = 0, width = 0, height = 0;
  for (int k = 0; k < sc.frameCount() && n < maxFrames; k += stride, ++n) {
    const arreg::sim::Image img = world.renderImage(k, cache);
    width = img.width;
    height = img.height;
    raw.write(reinterpret_cast<const char*>(img.pixels.data()), std::streamsize(img.pixels.size()));
    char name[32], hash[17];
    std::snprintf(name, sizeof name, "%04d.pgm", n);
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(img.pixels)));
    if (!arreg::sim::writePgm((out / "frames" / name).string(), img)) {
      std::cerr << "cannot write " << name << "\n";
      return 1;
    }
    list << n << ' ' << k << ' ' << hash << ' ' << double(k) / sc.frameRateHz << '\n';
  }
  writeModels(sc, out);
  const ImuStreams imu = makeImu(sc);
  std::ofstream arrivals(out / "imu_arrivals.txt");
  for (const auto& [ns, bytes] : imu.arrivals) arrivals << ns << ' ' << bytes << '\n';
  if (!raw || !list || !arrivals || !writeFile(out / "imu.xbus", imu.clean) ||
      !writeFile(out / "imu_faults.xbus", imu.faulty)) {
    std::cerr << "hil_session_export: cannot write into " << outDir << "\n";
    return 1;
  }
  std::ofstream(out / "summary.json") << "{\"frames\":" << n << ",\"width\":" << width << ",\"height\":" << height
                                      << ",\"imu_packets\":" << imu.packets << ",\"imu_bytes\":" << imu.clean.size()
                                      << ",\"imu_rate_hz\":" << sc.imu.rateHz
                                      << ",\"faulty_bytes\":" << imu.faulty.size()
                                      << ",\"faulty_intact_packets\":" << imu.intactInFaulty
                                      << ",\"faulty_corrupted_packets\":" << imu.corrupted
                                      << ",\"faulty_garbage_bursts\":" << imu.garbageBursts << "}\n";
  std::cout << "hil_session_export: " << n << " frames " << width << "x" << height << ", " << imu.packets
            << " IMU packets (" << imu.clean.size() << " bytes) into " << outDir << "\n";
  return 0;
}
