/// @file v4l2_grab.cpp
/// Guest-side HIL tool: a minimal V4L2 mmap capture that prints one line per captured frame,
///   {"frame_hash":"<FNV-1a 64 of the luma, row by row>","seq":<driver sequence>}
/// and at exit `v4l2_grab: frames=<n> dropped=<sequence gaps> timeouts=<n>` on stderr. It checks the camera
/// path of the HIL harness (vivid loopback of vivid_feed's frames, pixel-exact) independently of the firmware,
/// and stands in for arreg-fw's camera side until that program is in the initramfs.
///
///   v4l2_grab [--dev /dev/video0] [--width 640 --height 480] [--format grey|yuyv] [--fps 30] [--frames N]
/// Runs until N frames (0 = until SIGTERM/SIGINT). Exit 0, 77 device absent, 1 error (device and errno named).
#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

int xioctl(int fd, unsigned long req, void* arg) {
  int r;
  do {
    r = ioctl(fd, req, arg);
  } while (r < 0 && errno == EINTR && !gStop);
  return r;
}

int fail(const std::string& dev, const char* what) {
  std::fprintf(stderr, "v4l2_grab: %s %s: %s\n", dev.c_str(), what, std::strerror(errno));
  return 1;
}

std::uint64_t lumaHash(const std::uint8_t* p, unsigned w, unsigned h, unsigned bpl, bool yuyv) {
  std::uint64_t x = 0xcbf29ce484222325ull;
  for (unsigned y = 0; y < h; ++y)
    for (unsigned c = 0; c < w; ++c) x = (x ^ p[std::size_t(y) * bpl + (yuyv ? 2 * c : c)]) * 0x100000001b3ull;
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dev = "/dev/video0", format = "grey";
  unsigned width = 640, height = 480, fps = 30;
  long frames = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--dev") dev = v;
    else if (k == "--width") width = std::stoul(v);
    else if (k == "--height") height = std::stoul(v);
    else if (k == "--format") format = v;
    else if (k == "--fps") fps = std::stoul(v);
    else if (k == "--frames") frames = std::stol(v);
    else {
      std::fprintf(stderr, "v4l2_grab: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  int fd = open(dev.c_str(), O_RDWR | O_NONBLOCK);
  if (fd < 0)
    return errno == ENOENT ? (std::fprintf(stderr, "v4l2_grab: %s absent\n", dev.c_str()), 77) : fail(dev, "open");
  const bool yuyv = format == "yuyv";
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = width;
  f.fmt.pix.height = height;
  f.fmt.pix.pixelformat = yuyv ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_GREY;
  f.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd, VIDIOC_S_FMT, &f) < 0) return fail(dev, "S_FMT");
  const unsigned bpl = f.fmt.pix.bytesperline;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe = {1, fps};
  xioctl(fd, VIDIOC_S_PARM, &parm);
  v4l2_requestbuffers rb{};
  rb.count = 4;
  rb.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  rb.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd, VIDIOC_REQBUFS, &rb) < 0) return fail(dev, "REQBUFS");
  std::vector<std::uint8_t*> mem(rb.count);
  for (unsigned i = 0; i < rb.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(fd, VIDIOC_QUERYBUF, &b) < 0) return fail(dev, "QUERYBUF");
    void* m = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, b.m.offset);
    if (m == MAP_FAILED) return fail(dev, "mmap");
    mem[i] = static_cast<std::uint8_t*>(m);
    if (xioctl(fd, VIDIOC_QBUF, &b) < 0) return fail(dev, "QBUF");
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd, VIDIOC_STREAMON, &type) < 0) return fail(dev, "STREAMON");
  long got = 0, dropped = 0, timeouts = 0;
  long long lastSeq = -1;
  int rc = 0;
  while (!gStop && (frames == 0 || got < frames)) {
    pollfd p{fd, POLLIN, 0};
    int r = poll(&p, 1, 1000);
    if (r == 0) {
      ++timeouts;
      continue;
    }
    if (r < 0) {
      if (errno == EINTR) continue;
      rc = fail(dev, "poll");
      break;
    }
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd, VIDIOC_DQBUF, &b) < 0) {
      if (errno == EAGAIN) continue;
      rc = fail(dev, "DQBUF");  // ENODEV when the device vanished: the stats below still show what came before
      break;
    }
    if (lastSeq >= 0 && b.sequence > lastSeq + 1) dropped += b.sequence - lastSeq - 1;
    lastSeq = b.sequence;
    std::printf("{\"frame_hash\":\"%016llx\",\"seq\":%u}\n",
                static_cast<unsigned long long>(lumaHash(mem[b.index], width, height, bpl, yuyv)), b.sequence);
    ++got;
    if (xioctl(fd, VIDIOC_QBUF, &b) < 0) {
      rc = fail(dev, "QBUF");
      break;
    }
  }
  std::fflush(stdout);
  xioctl(fd, VIDIOC_STREAMOFF, &type);
  std::fprintf(stderr, "v4l2_grab: frames=%ld dropped=%ld timeouts=%ld\n", got, dropped, timeouts);
  return rc;
}
