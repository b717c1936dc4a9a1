#include "core/robot_geometry.hpp"

#include <string>

#include "core/validation.hpp"

namespace totalsim {

void RobotGeometry::Validate() const {
  RequireInRange("wheel_radius_m", wheel_radius_m, 0.0, 1.0, /*lo_open=*/true);
  RequireInRange("wheel_base_m", wheel_base_m, 0.0, 5.0, /*lo_open=*/true);
  RequireInRange("wheel_width_m", wheel_width_m, 0.0, 0.5, /*lo_open=*/true);
  for (int i = 0; i < 3; ++i) {
    RequireInRange("chassis_size_m[" + std::to_string(i) + "]", chassis_size_m[i], 0.0, 10.0,
                   /*lo_open=*/true);
  }
  RequireInRange("chassis_clearance_m", chassis_clearance_m, 0.0, 1.0);
}

}  // namespace totalsim
