/// @file vivid_feed.cpp
/// Guest-side HIL tool: plays a file of raw 8-bit luma frames into vivid's video output node, which vivid's
/// loopback copies into its capture node, where the program under test captures them through hal/linux.
///
///   vivid_feed --frames FILE --width W --height H [--format grey|yuyv] [--out /dev/video1] [--cap /dev/video0]
///              [--repeat K] [--fps F] [--pause-at N --pause-ms MS] [--skip N]... [--hold-ms MS] [--setup-only]
///              [--wait-captured FILE [--wait-ms MS]] [--count N]
///   vivid_feed --set-ctrl ID=VALUE... [--cap /dev/video0]     (fault injection, see main())
///
/// FILE holds W*H bytes per frame, frames back to back (the session's luma, row by row). Each frame is queued K
/// times in a row (default 3): vivid's output side consumes one buffer per output frame period and the capture
/// side copies whichever output buffer is current, so a frame shown for K output periods is captured at least
/// once even when the capture runs at the same rate. YUYV frames get chroma 128. --wait-captured FILE closes the
/// loop: a frame stays on until the program under test has printed its frame_hash into FILE (its stdout), at most
/// MS ms (default 10000), so a slow guest still sees every frame.
///
/// Set-up (--setup-only, before the capture side streams): capture input 3 (HDMI 0), output 1 (HDMI 0), loop_video=1 and
/// osd_text_mode=2 (no text over the frame) on the capture node, the same format on both nodes with
/// bytesperline/sizeimage cleared first (vivid keeps a stale larger stride otherwise), S_PARM on both.
/// Faults: --pause-at N --pause-ms MS stops queueing before frame N for MS ms; --skip N never queues frame N.
/// Prints `vivid_feed: fed=<frames> queued=<buffers> skipped=<n>` on stdout at the end. Exit 0 on success,
/// 77 when the devices are absent, 1 on any other error (each message names the device and the errno text).
#include <fcntl.h>
#include <linux/v4l2-dv-timings.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr std::uint32_t kCidLoopVideo = 0x00f0f025;    // vivid "Loop Video"
constexpr std::uint32_t kCidOsdTextMode = 0x00f0f001;  // vivid "OSD Text Mode"; 2 = none
constexpr unsigned kBuffers = 4;

struct Args {
  std::string frames, out = "/dev/video1", cap = "/dev/video0", format = "grey", waitFile;
  long waitMs = 10000;
  long count = -1;  ///< --count N: only the first N frames of the file
  unsigned width = 640, height = 480, repeat = 3, fps = 30;
  long pauseAt = -1, pauseMs = 0, holdMs = 0;
  std::set<long> skip;
  std::vector<std::pair<std::uint32_t, int>> ctrls;  ///< --set-ctrl ID=VALUE on the capture node, then exit
  bool setupOnly = false;
};

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do {
    r = ioctl(fd, req, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

bool fail(const char* what, const std::string& dev) {
  std::fprintf(stderr, "vivid_feed: %s %s: %s\n", dev.c_str(), what, std::strerror(errno));
  return false;
}

bool parseArgs(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    if (k == "--setup-only") {
      a.setupOnly = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "vivid_feed: %s needs a value\n", k.c_str());
      return false;
    }
    std::string v = argv[++i];
    if (k == "--frames") a.frames = v;
    else if (k == "--out") a.out = v;
    else if (k == "--cap") a.cap = v;
    else if (k == "--format") a.format = v;
    else if (k == "--width") a.width = std::stoul(v);
    else if (k == "--height") a.height = std::stoul(v);
    else if (k == "--repeat") a.repeat = std::stoul(v);
    else if (k == "--fps") a.fps = std::stoul(v);
    else if (k == "--pause-at") a.pauseAt = std::stol(v);
    else if (k == "--pause-ms") a.pauseMs = std::stol(v);
    else if (k == "--skip") a.skip.insert(std::stol(v));
    else if (k == "--hold-ms") a.holdMs = std::stol(v);
    else if (k == "--wait-captured") a.waitFile = v;
    else if (k == "--wait-ms") a.waitMs = std::stol(v);
    else if (k == "--count") a.count = std::stol(v);
    else if (k == "--set-ctrl" && v.find('=') != std::string::npos)
      a.ctrls.emplace_back(std::uint32_t(std::stoul(v.substr(0, v.find('=')), nullptr, 0)),
                           std::stoi(v.substr(v.find('=') + 1)));
    else {
      std::fprintf(stderr, "vivid_feed: unknown option %s\n", k.c_str());
      return false;
    }
  }
  if (a.format != "grey" && a.format != "yuyv") {
    std::fprintf(stderr, "vivid_feed: format grey|yuyv\n");
    return false;
  }
  if (a.repeat == 0) a.repeat = 1;
  return a.setupOnly || !a.frames.empty() || !a.ctrls.empty();
}

std::uint32_t fourcc(const Args& a) { return a.format == "grey" ? V4L2_PIX_FMT_GREY : V4L2_PIX_FMT_YUYV; }

bool setFormat(int fd, v4l2_buf_type type, const Args& a, const std::string& dev) {
  v4l2_format f{};
  f.type = type;
  f.fmt.pix.width = a.width;
  f.fmt.pix.height = a.height;
  f.fmt.pix.pixelformat = fourcc(a);
  f.fmt.pix.field = V4L2_FIELD_NONE;
  f.fmt.pix.bytesperline = 0;  // cleared on purpose: vivid keeps a stale stride otherwise
  f.fmt.pix.sizeimage = 0;
  if (xioctl(fd, VIDIOC_S_FMT, &f) < 0) return fail("S_FMT", dev);
  if (f.fmt.pix.width != a.width || f.fmt.pix.height != a.height || f.fmt.pix.pixelformat != fourcc(a)) {
    std::fprintf(stderr, "vivid_feed: %s refused %ux%u %s\n", dev.c_str(), a.width, a.height, a.format.c_str());
    return false;
  }
  v4l2_streamparm p{};
  p.type = type;
  auto& tpf = type == V4L2_BUF_TYPE_VIDEO_OUTPUT ? p.parm.output.timeperframe : p.parm.capture.timeperframe;
  tpf.numerator = 1;
  tpf.denominator = a.fps;
  xioctl(fd, VIDIOC_S_PARM, &p);  // HDMI timings may fix the rate; not an error
  return true;
}

bool setCtrl(int fd, std::uint32_t id, int value, const std::string& dev) {
  v4l2_control c{id, value};
  return xioctl(fd, VIDIOC_S_CTRL, &c) == 0 || fail("S_CTRL", dev);
}

/// The HDMI input's frame rate comes from its DV timings (S_PARM does not apply to it), and vivid's default 720p60
/// asks a TCG guest for 60 captures a second. CEA 1280x720p30 halves that. Measured: a CVT reduced-blanking 720p
/// timing at 5-20 fps is refused (EINVAL), and with CEA 1080p24 the 640x480 formats no longer loop (the capture
/// shows the test pattern); 720p30 loops every frame pixel for pixel. Both nodes get the same timings.
bool setTimings(int fd, const std::string& dev) {
  v4l2_dv_timings t = V4L2_DV_BT_CEA_1280X720P30;
  return xioctl(fd, VIDIOC_S_DV_TIMINGS, &t) == 0 || fail("S_DV_TIMINGS 720p30", dev);
}

bool setupCapture(const Args& a) {
  int fd = open(a.cap.c_str(), O_RDWR);
  if (fd < 0) return fail("open", a.cap);
  int input = 3;  // HDMI 0: the webcam input cannot loop
  bool ok = (xioctl(fd, VIDIOC_S_INPUT, &input) == 0 || fail("S_INPUT 3", a.cap)) && setTimings(fd, a.cap) &&
            setCtrl(fd, kCidLoopVideo, 1, a.cap) && setCtrl(fd, kCidOsdTextMode, 2, a.cap) &&
            setFormat(fd, V4L2_BUF_TYPE_VIDEO_CAPTURE, a, a.cap);
  close(fd);
  return ok;
}

struct Out {
  int fd = -1;
  std::vector<std::uint8_t*> mem;
  std::vector<std::size_t> len;
};

bool openOutput(const Args& a, Out& o) {
  o.fd = open(a.out.c_str(), O_RDWR);
  if (o.fd < 0) return fail("open", a.out);
  int output = 1;
  if (xioctl(o.fd, VIDIOC_S_OUTPUT, &output) < 0) return fail("S_OUTPUT 1", a.out);
  if (!setTimings(o.fd, a.out) || !setFormat(o.fd, V4L2_BUF_TYPE_VIDEO_OUTPUT, a, a.out)) return false;
  v4l2_requestbuffers rb{};
  rb.count = kBuffers;
  rb.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  rb.memory = V4L2_MEMORY_MMAP;
  if (xioctl(o.fd, VIDIOC_REQBUFS, &rb) < 0 || rb.count < 2) return fail("REQBUFS", a.out);
  for (unsigned i = 0; i < rb.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(o.fd, VIDIOC_QUERYBUF, &b) < 0) return fail("QUERYBUF", a.out);
    void* m = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, o.fd, b.m.offset);
    if (m == MAP_FAILED) return fail("mmap", a.out);
    o.mem.push_back(static_cast<std::uint8_t*>(m));
    o.len.push_back(b.length);
  }
  return true;
}

void fill(const Args& a, const std::uint8_t* luma, std::uint8_t* dst) {
  if (a.format == "grey") {
    std::memcpy(dst, luma, std::size_t(a.width) * a.height);
    return;
  }
  for (std::size_t i = 0, n = std::size_t(a.width) * a.height; i < n; ++i) {
    dst[2 * i] = luma[i];
    dst[2 * i + 1] = 128;
  }
}

/// Gets a free buffer index: one never queued yet, or the next one the driver has consumed.
bool freeBuffer(const Args& a, Out& o, unsigned& queued, unsigned& index) {
  if (queued < o.mem.size()) {
    index = queued++;
    return true;
  }
  pollfd p{o.fd, POLLOUT, 0};
  if (poll(&p, 1, 5000) <= 0) {
    errno = ETIMEDOUT;
    return fail("poll for a consumed buffer", a.out);
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  b.memory = V4L2_MEMORY_MMAP;
  if (xioctl(o.fd, VIDIOC_DQBUF, &b) < 0) return fail("DQBUF", a.out);
  index = b.index;
  return true;
}

bool queue(const Args& a, Out& o, unsigned index, const std::uint8_t* luma) {
  fill(a, luma, o.mem[index]);
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = index;
  b.bytesused = a.format == "grey" ? a.width * a.height : 2 * a.width * a.height;
  b.field = V4L2_FIELD_NONE;
  return xioctl(o.fd, VIDIOC_QBUF, &b) == 0 || fail("QBUF", a.out);
}

std::uint64_t fnv1a64(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

/// The frame hashes the program under test has printed so far (`"frame_hash":"<16 hex>"` in its stdout file),
/// read incrementally.
struct CapturedLog {
  std::string path;
  long offset = 0;
  std::string tail;
  std::set<std::uint64_t> seen;

  void poll() {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;
    std::fseek(f, offset, SEEK_SET);
    char buf[8192];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) {
      tail.append(buf, n);
      offset += long(n);
    }
    std::fclose(f);
    static const std::string key = "\"frame_hash\":\"";
    std::size_t at = 0;
    for (std::size_t k; (k = tail.find(key, at)) != std::string::npos && k + key.size() + 16 <= tail.size();) {
      seen.insert(std::strtoull(tail.substr(k + key.size(), 16).c_str(), nullptr, 16));
      at = k + key.size() + 16;
    }
    tail.erase(0, at);
  }
};

std::vector<std::uint8_t> readFrames(const Args& a, std::size_t& count) {
  std::vector<std::uint8_t> data;
  FILE* f = std::fopen(a.frames.c_str(), "rb");
  if (!f) {
    std::fprintf(stderr, "vivid_feed: %s: %s\n", a.frames.c_str(), std::strerror(errno));
    return data;
  }
  std::uint8_t chunk[65536];
  for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, f)) > 0;) data.insert(data.end(), chunk, chunk + n);
  std::fclose(f);
  const std::size_t frame = std::size_t(a.width) * a.height;
  count = data.size() / frame;
  if (data.size() % frame != 0)
    std::fprintf(stderr, "vivid_feed: %s: %zu trailing bytes at byte offset %zu ignored (not a whole frame)\n",
                 a.frames.c_str(), data.size() % frame, count * frame);
  return data;
}

int play(const Args& a) {
  std::size_t count = 0;
  std::vector<std::uint8_t> data = readFrames(a, count);
  if (a.count >= 0 && std::size_t(a.count) < count) count = std::size_t(a.count);
  if (count == 0) return 1;
  Out o;
  if (!openOutput(a, o)) return 1;
  unsigned queued = 0, buffers = 0, fed = 0, skipped = 0;
  bool streaming = false;
  const std::size_t frame = std::size_t(a.width) * a.height;
  CapturedLog captured;
  captured.path = a.waitFile;
  unsigned waited = 0, notSeen = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (a.skip.count(long(k))) {
      ++skipped;
      continue;
    }
    if (long(k) == a.pauseAt) std::this_thread::sleep_for(std::chrono::milliseconds(a.pauseMs));
    const std::uint8_t* luma = data.data() + k * frame;
    const std::uint64_t hash = fnv1a64(luma, frame);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.waitMs);
    // Closed loop (--wait-captured): keep showing frame k until the program has printed its hash, so every frame
    // is captured whatever the guest's speed; without it, exactly `repeat` output periods.
    for (unsigned r = 0;; ++r) {
      if (r >= a.repeat) {
        if (a.waitFile.empty()) break;
        captured.poll();
        if (captured.seen.count(hash)) break;
        if (std::chrono::steady_clock::now() > deadline) {
          ++notSeen;
          break;
        }
        if (r == a.repeat) ++waited;
      }
      unsigned index = 0;
      if (!freeBuffer(a, o, queued, index) || !queue(a, o, index, luma)) return 1;
      ++buffers;
      int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
      if (!streaming && queued == o.mem.size()) {
        if (xioctl(o.fd, VIDIOC_STREAMON, &type) < 0) return fail("STREAMON", a.out), 1;
        streaming = true;
      }
    }
    ++fed;
  }
  if (!a.waitFile.empty())
    std::printf("vivid_feed: closed loop: %u frames needed more than %u periods, %u never seen in %ld ms\n", waited,
                a.repeat, notSeen, a.waitMs);
  // Keep showing the last frame (the capture side lags 3-5 buffers; --hold-ms lets the host take a screen dump
  // while the firmware still sees the last scene).
  std::printf("vivid_feed: holding fed=%u\n", fed);
  std::fflush(stdout);
  const auto holdEnd = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.holdMs);
  for (unsigned i = 0; streaming && (i < o.mem.size() || std::chrono::steady_clock::now() < holdEnd); ++i) {
    unsigned index = 0;
    if (!freeBuffer(a, o, queued, index) || !queue(a, o, index, data.data() + (count - 1) * frame)) return 1;
  }
  std::printf("vivid_feed: fed=%u queued=%u skipped=%u\n", fed, buffers, skipped);
  std::fflush(stdout);
  int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  xioctl(o.fd, VIDIOC_STREAMOFF, &type);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parseArgs(argc, argv, a)) {
    std::fprintf(stderr,
                 "usage: vivid_feed --frames FILE --width W --height H [--format grey|yuyv] [--out DEV] "
                 "[--cap DEV] [--repeat K] [--fps F] [--pause-at N --pause-ms MS] [--skip N] [--setup-only]\n");
    return 2;
  }
  if (access(a.out.c_str(), F_OK) != 0 || access(a.cap.c_str(), F_OK) != 0) {
    std::fprintf(stderr, "vivid_feed: %s or %s absent (vivid not loaded?)\n", a.cap.c_str(), a.out.c_str());
    return 77;
  }
  if (!a.ctrls.empty()) {
    // Fault injection through vivid's own controls, e.g. 0x00f0f040 "Percentage of Dropped Buffers" (100 stops
    // the capture stream, buffers are never returned, sequence numbers still advance) and 0x00f0f041
    // "Disconnect" (the nodes unregister: the open file gets ENODEV, as a USB camera pulled out).
    int fd = open(a.cap.c_str(), O_RDWR);
    if (fd < 0) return fail("open", a.cap), 1;
    for (const auto& [id, value] : a.ctrls)
      if (!setCtrl(fd, id, value, a.cap)) return 1;
    close(fd);
    return 0;
  }
  // The capture node is set up once, before the program under test opens it (S_INPUT and S_FMT are refused while
  // it streams); playing only touches the output node.
  if (a.setupOnly) return setupCapture(a) ? 0 : 1;
  return play(a);
}
