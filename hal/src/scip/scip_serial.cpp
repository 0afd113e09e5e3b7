// Serial device set-up for the SCIP scanner (see scip_serial.hpp).
#include "orbit/hal/scip/scip_serial.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "orbit/hal/unique_fd.hpp"

namespace orbit::hal::scip {

namespace {

SerialOpenResult failure(SerialError error, int err, const char* path, const char* what) noexcept {
  SerialOpenResult r;
  r.error = error;
  r.errno_value = err;
  std::snprintf(r.message.data(), r.message.size(), "%s: %s (%s)", path, what, std::strerror(err));
  return r;
}

SerialOpenResult open_failure(int err, const char* path) noexcept {
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return failure(SerialError::kNoSuchDevice, err, path,
                     "no such device: is the scanner plugged in?");
    case EACCES:
    case EPERM:
      return failure(SerialError::kPermissionDenied, err, path,
                     "permission denied: add the user to group dialout (then log in again)");
    case EBUSY:
      return failure(SerialError::kBusy, err, path,
                     "device busy: another process has it open (ModemManager, a second orbitd?)");
    default:
      return failure(SerialError::kOther, err, path, "cannot open");
  }
}

}  // namespace

SerialOpenResult open_serial(const char* path) noexcept {
  if (path == nullptr || path[0] == '\0') {
    return failure(SerialError::kNoSuchDevice, ENOENT, "(empty path)", "no device path given");
  }
  UniqueFd fd(::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    return open_failure(errno, path);
  }
  termios tio{};
  if (tcgetattr(fd.get(), &tio) != 0) {
    const int err = errno;
    if (err == ENOTTY || err == EINVAL) {
      return failure(SerialError::kNotATty, err, path,
                     "not a serial device (a regular file or a socket?)");
    }
    return open_failure(err, path);
  }
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, B115200);
  cfsetospeed(&tio, B115200);
  if (tcsetattr(fd.get(), TCSANOW, &tio) != 0) {
    return open_failure(errno, path);
  }
  // Exclusive: a second opener (another orbitd) gets EBUSY instead of stealing half the bytes.
  ioctl(fd.get(), TIOCEXCL);
  // Bytes queued before we opened (a stream left running, line noise) are not ours.
  tcflush(fd.get(), TCIOFLUSH);
  SerialOpenResult r;
  r.fd = fd.release();
  return r;
}

}  // namespace orbit::hal::scip
