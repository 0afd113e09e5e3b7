// orbit-depthd: the wrist depth camera's driver process. Per frame: ROI rays -> the robust
// surface-point estimate -> one DepthPacket sent to orbitd's Unix datagram socket. A separate
// process so a hung camera driver cannot stall orbitd's RT loop; systemd restarts it.
//
// Exit codes: 0 stopped by SIGINT/SIGTERM; 1 start-up failed (arguments, no device, socket);
// 2 the camera stopped delivering frames (no frame within --frame-timeout) or the stream failed.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "orbit/fw/depthd/depth_pipeline.hpp"
#include "orbit/fw/depthd/openni_source.hpp"
#include "orbit/hal/depth/depth_socket.hpp"
#include "orbit/hal/monotonic_clock.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) {
  g_stop = 1;
}

constexpr const char* kUsage =
    "usage: orbit-depthd --socket PATH [--device URI] [--roi-half-angle RAD] [--max-rays N]\n"
    "                    [--min-range M] [--max-range M] [--frame-timeout S]\n"
    "  --socket PATH        orbitd's depth socket (Unix datagram), e.g. /run/orbit/depth.sock\n"
    "  --device URI         OpenNI2 device URI (default: the first device found)\n"
    "  --roi-half-angle RAD region of interest around the optical axis (default 0.14)\n"
    "  --max-rays N         rays per frame, 1..768 (default 768)\n"
    "  --min-range M        nearer returns are holes (default 0.05)\n"
    "  --max-range M        farther returns are holes (default 5.0)\n"
    "  --frame-timeout S    no frame for this long: exit 2 (default 1.0)\n";

struct Options {
  std::string socket;
  orbit::fw::OpenNiOptions camera;
  orbit::fw::DepthPipelineConfig pipeline;
  double frame_timeout = 1.0;
};

double parse_double(std::string_view key, const char* text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0) {
    throw std::invalid_argument(std::string(key) + ": not a number: '" + text + "'");
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) {
      throw std::invalid_argument(std::string(a) + ": missing value (or unknown option)");
    }
    const char* v = argv[++i];
    if (a == "--socket") {
      o.socket = v;
    } else if (a == "--device") {
      o.camera.uri = v;
    } else if (a == "--roi-half-angle") {
      o.pipeline.estimator.roi_half_angle = parse_double(a, v);
    } else if (a == "--max-rays") {
      const std::string_view s = v;
      int n = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        throw std::invalid_argument("--max-rays: not an integer: '" + std::string(s) + "'");
      }
      o.pipeline.max_rays = n;
    } else if (a == "--min-range") {
      o.pipeline.estimator.min_range = parse_double(a, v);
    } else if (a == "--max-range") {
      o.pipeline.estimator.max_range = parse_double(a, v);
    } else if (a == "--frame-timeout") {
      o.frame_timeout = parse_double(a, v);
      if (!(o.frame_timeout > 0.0 && o.frame_timeout <= 60.0)) {
        throw std::invalid_argument("--frame-timeout: need (0, 60] s");
      }
    } else {
      throw std::invalid_argument("unknown option '" + std::string(a) + "'");
    }
  }
  if (o.socket.empty()) {
    throw std::invalid_argument("--socket PATH is required");
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    opt = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orbit-depthd: %s\n%s", e.what(), kUsage);
    return 1;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);

  std::unique_ptr<orbit::fw::OpenNiSource> camera;
  std::unique_ptr<orbit::fw::DepthPipeline> pipeline;
  std::unique_ptr<orbit::hal::DepthSocketSender> sender;
  try {
    sender = std::make_unique<orbit::hal::DepthSocketSender>(opt.socket);
    camera = std::make_unique<orbit::fw::OpenNiSource>(opt.camera);
    opt.pipeline.session = orbit::fw::new_depth_session();
    pipeline = std::make_unique<orbit::fw::DepthPipeline>(opt.pipeline, camera->intrinsics(),
                                                          camera->width(), camera->height());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orbit-depthd: %s\n", e.what());
    return 1;
  }
  const orbit::fw::DepthIntrinsics& k = camera->intrinsics();
  std::fprintf(stderr,
               "orbit-depthd: %s: %dx%d, fx %.1f fy %.1f cx %.1f cy %.1f px; %d rays (stride %d) "
               "-> %s\n",
               camera->device_name().c_str(), camera->width(), camera->height(), k.fx, k.fy, k.cx,
               k.cy, pipeline->plan().count, pipeline->plan().stride, opt.socket.c_str());

  const auto timeout_ns = static_cast<std::int64_t>(opt.frame_timeout * 1e9);
  std::int64_t last_frame_ns = orbit::hal::monotonic_now_ns();
  std::uint64_t frames = 0;
  std::uint64_t confident = 0;
  std::uint64_t stream_errors = 0;
  int rc = 0;
  while (g_stop == 0) {
    orbit::fw::DepthFrameView view;
    // Short waits so a signal is seen promptly (waitForAnyStream is not interrupted by one).
    const orbit::fw::FrameWait w = camera->wait(100, view);
    const std::int64_t now = orbit::hal::monotonic_now_ns();
    if (w == orbit::fw::FrameWait::frame) {
      last_frame_ns = now;
      const orbit::hal::DepthPacket& p = pipeline->process(view, true, camera->frames_dropped());
      sender->send(p);
      ++frames;
      confident += p.measurement.confident ? 1 : 0;
      continue;
    }
    if (w == orbit::fw::FrameWait::error) {
      ++stream_errors;
      const timespec pause{0, 10'000'000};  // an erroring stream must not spin
      ::nanosleep(&pause, nullptr);
    }
    if (now - last_frame_ns >= timeout_ns) {
      std::fprintf(stderr, "orbit-depthd: no depth frame for %.1f s (%s): the camera hung\n",
                   opt.frame_timeout,
                   w == orbit::fw::FrameWait::error ? camera->last_error() : "timeout");
      rc = 2;
      break;
    }
  }
  const orbit::hal::DepthSenderCounters& c = sender->counters();
  std::fprintf(
      stderr,
      "orbit-depthd: %llu frames (%llu confident), %u dropped by the camera, %llu stream "
      "errors; packets: %llu sent, %llu without receiver, %llu queue full, %llu errors\n",
      static_cast<unsigned long long>(frames), static_cast<unsigned long long>(confident),
      camera->frames_dropped(), static_cast<unsigned long long>(stream_errors),
      static_cast<unsigned long long>(c.sent), static_cast<unsigned long long>(c.no_receiver),
      static_cast<unsigned long long>(c.queue_full), static_cast<unsigned long long>(c.errors));
  return rc;
}
