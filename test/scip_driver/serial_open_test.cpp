// scip::open_serial: the errors an operator meets (missing device, wrong file) and a pty working.
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "orbit/hal/scip/scip_serial.hpp"

namespace {

using orbit::hal::scip::open_serial;
using orbit::hal::scip::SerialError;

TEST(ScipSerial, MissingDeviceSaysNoSuchDevice) {
  const auto r = open_serial("/dev/orbit-no-such-scanner");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, SerialError::kNoSuchDevice);
  EXPECT_NE(std::string(r.message.data()).find("no such device"), std::string::npos)
      << r.message.data();
}

TEST(ScipSerial, RegularFileIsNotATty) {
  char path[] = "/tmp/orbit-scip-notatty-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  const auto r = open_serial(path);
  ::unlink(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, SerialError::kNotATty);
  EXPECT_NE(std::string(r.message.data()).find("not a serial device"), std::string::npos)
      << r.message.data();
}

TEST(ScipSerial, PtySlaveOpensRawNonBlocking) {
  int master = -1;
  int slave = -1;
  char name[128] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  const auto r = open_serial(name);
  ASSERT_TRUE(r.ok()) << r.message.data();
  termios tio{};
  ASSERT_EQ(tcgetattr(r.fd, &tio), 0);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);  // raw: no line editing, no echo
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_NE(tio.c_cflag & CLOCAL, 0u);
  EXPECT_NE(tio.c_cflag & CREAD, 0u);
  EXPECT_EQ(tio.c_cc[VMIN], 0);
  EXPECT_EQ(tio.c_cc[VTIME], 0);
  EXPECT_EQ(cfgetispeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_NE(fcntl(r.fd, F_GETFL) & O_NONBLOCK, 0);
  EXPECT_NE(fcntl(r.fd, F_GETFD) & FD_CLOEXEC, 0);
  char c = 0;
  // Nothing there, and it does not block: VMIN = VTIME = 0 makes read() return 0 at once (Linux
  // n_tty), O_NONBLOCK alone would give -1/EAGAIN.
  EXPECT_LE(::read(r.fd, &c, 1), 0);
  // Bytes really pass: master -> slave.
  ASSERT_EQ(::write(master, "QT\n", 3), 3);
  char buf[8] = {};
  ssize_t n = 0;
  for (int i = 0; i < 1000 && n <= 0; ++i) {
    n = ::read(r.fd, buf, sizeof(buf));
    if (n <= 0) {
      usleep(1000);
    }
  }
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n > 0 ? n : 0)), "QT\n");
  // A second opener is refused while we hold it (TIOCEXCL): "busy".
  // (root bypasses TIOCEXCL, so the check only means something for an ordinary user.)
  if (geteuid() != 0) {
    const auto second = open_serial(name);
    EXPECT_FALSE(second.ok());
    EXPECT_EQ(second.error, SerialError::kBusy) << second.message.data();
  }
  ::close(r.fd);
  ::close(slave);
  ::close(master);
}

}  // namespace
