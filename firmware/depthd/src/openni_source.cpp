// The OpenNI2 depth stream (see openni_source.hpp).
#include "orbit/fw/depthd/openni_source.hpp"

#include <OpenNI.h>

#include "orbit/hal/monotonic_clock.hpp"

namespace orbit::fw {

namespace {

// OpenNI2's detail text, on one line: it comes with tabs and newlines.
std::string extended_error() {
  const char* e = openni::OpenNI::getExtendedError();
  std::string out;
  for (; e != nullptr && *e != '\0'; ++e) {
    const bool space = *e == ' ' || *e == '\t' || *e == '\n' || *e == '\r';
    if (!space) {
      out += *e;
    } else if (!out.empty() && out.back() != ' ') {
      out += ' ';
    }
  }
  while (!out.empty() && out.back() == ' ') {
    out.pop_back();
  }
  return out.empty() ? std::string("no detail from OpenNI2") : out;
}

}  // namespace

struct OpenNiSource::Impl {
  bool initialized = false;
  openni::Device device;
  openni::VideoStream stream;
  openni::VideoFrameRef frame;
  bool started = false;

  ~Impl() {
    if (started) {
      stream.stop();
    }
    if (stream.isValid()) {
      stream.destroy();
    }
    if (device.isValid()) {
      device.close();
    }
    if (initialized) {
      openni::OpenNI::shutdown();
    }
  }
};

OpenNiSource::OpenNiSource(const OpenNiOptions& options) : impl_(std::make_unique<Impl>()) {
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    throw OpenNiError("OpenNI2 initialisation failed: " + extended_error());
  }
  impl_->initialized = true;

  const char* uri = options.uri.empty() ? openni::ANY_DEVICE : options.uri.c_str();
  if (impl_->device.open(uri) != openni::STATUS_OK) {
    throw OpenNiError("no OpenNI2 depth device found" +
                      (options.uri.empty() ? std::string() : " at '" + options.uri + "'") + ": " +
                      extended_error() + " (is it plugged in, udev rules?)");
  }
  name_ = impl_->device.getDeviceInfo().getName();
  if (!impl_->device.hasSensor(openni::SENSOR_DEPTH) ||
      impl_->stream.create(impl_->device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    throw OpenNiError("OpenNI2 device '" + name_ + "' has no depth stream: " + extended_error());
  }
  openni::VideoMode mode = impl_->stream.getVideoMode();
  mode.setResolution(options.width, options.height);
  mode.setFps(options.fps);
  mode.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
  if (impl_->stream.setVideoMode(mode) != openni::STATUS_OK) {
    throw OpenNiError("OpenNI2 device '" + name_ + "': depth mode " +
                      std::to_string(options.width) + "x" + std::to_string(options.height) + " @" +
                      std::to_string(options.fps) + " Hz, 1 mm not supported: " + extended_error());
  }
  // Mirroring flips u: the ray geometry (frame_to_rays.hpp) assumes an unmirrored image.
  if (impl_->stream.isPropertySupported(openni::STREAM_PROPERTY_MIRRORING) &&
      impl_->stream.setMirroringEnabled(false) != openni::STATUS_OK) {
    throw OpenNiError("OpenNI2 device '" + name_ +
                      "': cannot disable mirroring: " + extended_error());
  }
  if (impl_->stream.start() != openni::STATUS_OK) {
    throw OpenNiError("OpenNI2 device '" + name_ +
                      "': depth stream does not start: " + extended_error());
  }
  impl_->started = true;
  const openni::VideoMode actual = impl_->stream.getVideoMode();
  width_ = actual.getResolutionX();
  height_ = actual.getResolutionY();
  const double hfov = impl_->stream.getHorizontalFieldOfView();
  const double vfov = impl_->stream.getVerticalFieldOfView();
  if (!(hfov > 0.0 && hfov < 3.0 && vfov > 0.0 && vfov < 3.0)) {
    throw OpenNiError("OpenNI2 device '" + name_ + "' reports an invalid field of view");
  }
  intrinsics_ = intrinsics_from_fov(width_, height_, hfov, vfov);
}

OpenNiSource::~OpenNiSource() = default;

FrameWait OpenNiSource::wait(int timeout_ms, DepthFrameView& view) noexcept {
  openni::VideoStream* streams[] = {&impl_->stream};
  int ready = -1;
  const openni::Status rc = openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms);
  if (rc == openni::STATUS_TIME_OUT) {
    return FrameWait::timeout;
  }
  if (rc != openni::STATUS_OK || impl_->stream.readFrame(&impl_->frame) != openni::STATUS_OK ||
      !impl_->frame.isValid()) {
    const char* e = openni::OpenNI::getExtendedError();
    error_ = (e != nullptr && *e != '\0') ? e : "OpenNI2 readFrame failed";
    return FrameWait::error;
  }
  const std::int64_t now = hal::monotonic_now_ns();
  const openni::VideoFrameRef& f = impl_->frame;
  if (f.getWidth() != width_ || f.getHeight() != height_ || f.getStrideInBytes() < 2 * width_) {
    error_ = "frame of an unexpected size";
    return FrameWait::error;
  }
  const int index = f.getFrameIndex();
  if (has_index_ && index - last_index_ > 1) {
    dropped_ += static_cast<std::uint32_t>(index - last_index_ - 1);
  }
  has_index_ = true;
  last_index_ = index;
  view.pixels = static_cast<const std::uint16_t*>(f.getData());
  view.width = f.getWidth();
  view.height = f.getHeight();
  view.stride = f.getStrideInBytes() / 2;
  view.stamp_ns = now;
  return FrameWait::frame;
}

}  // namespace orbit::fw
