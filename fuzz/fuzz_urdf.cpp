// libFuzzer entry: robot descriptions (URDF, through urdfdom) come from users' files: any
// text must give a chain from panda_link0 to panda_link8 or raise tec::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tec/core/error.hpp"
#include "tec/robot/robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const tec::robot::Chain c = tec::robot::parse_urdf(xml, "fuzz.urdf", "panda_link0", "panda_link8");
    (void)c.effort_limits();
    (void)tec::robot::kinematics(c, Eigen::VectorXd::Constant(c.dof(), 0.1));  // what the controller does next
  } catch (const tec::Error&) {
  }
  return 0;
}
