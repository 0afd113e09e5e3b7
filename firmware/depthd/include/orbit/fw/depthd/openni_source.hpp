// The wrist RGB-D sensor's depth stream through OpenNI2 (Kinect / Xtion / PrimeSense): open a
// device, start a 640 x 480 @ 30 Hz millimetre depth stream, hand out frames with a timeout so a
// hung camera is noticed. Only orbit-depthd uses it (OpenNI2 stays out of every library).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "orbit/fw/depthd/depth_frame.hpp"

namespace orbit::fw {

class OpenNiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OpenNiOptions {
  std::string uri;  // empty: the first device found (openni::ANY_DEVICE)
  int width = 640;
  int height = 480;
  int fps = 30;
};

enum class FrameWait { frame, timeout, error };

class OpenNiSource {
 public:
  // Initialises OpenNI2, opens the device, creates and starts the depth stream. Throws
  // OpenNiError with a message for the operator (no device: "no OpenNI2 depth device found: ...").
  explicit OpenNiSource(const OpenNiOptions& options);
  ~OpenNiSource();
  OpenNiSource(const OpenNiSource&) = delete;
  OpenNiSource& operator=(const OpenNiSource&) = delete;

  // Waits up to timeout_ms for the next frame. On frame: view points into the driver's buffer,
  // valid until the next wait(); stamp_ns = CLOCK_MONOTONIC when the frame was handed over;
  // dropped grows by the gap in the driver's frame index.
  FrameWait wait(int timeout_ms, DepthFrameView& view) noexcept;

  const DepthIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  std::uint32_t frames_dropped() const noexcept { return dropped_; }
  const std::string& device_name() const noexcept { return name_; }
  // What the last FrameWait::error was (a static or OpenNI2-owned string).
  const char* last_error() const noexcept { return error_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  DepthIntrinsics intrinsics_{};
  int width_ = 0;
  int height_ = 0;
  std::uint32_t dropped_ = 0;
  bool has_index_ = false;
  int last_index_ = 0;
  std::string name_;
  const char* error_ = "";
};

}  // namespace orbit::fw
