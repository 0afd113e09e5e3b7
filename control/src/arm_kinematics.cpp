#include "orbit/control/arm_kinematics.hpp"
