// Opening the scanner's serial device (the URG-04LX is a USB-ACM device, /dev/ttyACM0): raw
// 8N1 at 115200 baud, non-blocking. USB-ACM ignores the baud rate, but a real RS-232 link or
// an adapter does not, so it is set anyway. Init-time code: returns a result with a message
// instead of throwing, so orbitd's scanner thread can retry quietly while the device is missing.
#pragma once

#include <array>

namespace orbit::hal::scip {

enum class SerialError {
  kNone,
  kNoSuchDevice,      // ENOENT / ENODEV / ENXIO: not plugged in (or the path is wrong)
  kPermissionDenied,  // EACCES / EPERM
  kBusy,              // EBUSY, or another process holds an exclusive lock (TIOCEXCL)
  kNotATty,           // opened, but not a terminal device (tcgetattr fails with ENOTTY)
  kOther,             // any other errno (the message says which)
};

struct SerialOpenResult {
  int fd = -1;  // >= 0 on success: the caller owns it (hal::UniqueFd)
  SerialError error = SerialError::kNone;
  int errno_value = 0;
  std::array<char, 256> message{};  // NUL-terminated, empty on success
  bool ok() const noexcept { return fd >= 0; }
};

// open(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC), cfmakeraw, 115200 8N1, CLOCAL | CREAD,
// VMIN = VTIME = 0, tcflush(TCIOFLUSH). Works on a pseudo-terminal slave as well.
SerialOpenResult open_serial(const char* path) noexcept;

}  // namespace orbit::hal::scip
