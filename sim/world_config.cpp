#include "sim/world_config.hpp"

#include "core/validation.hpp"

namespace totalsim::sim {

void PhysicsParams::Validate() const {
  RequireInRange("step_s", step_s, 0.0, 0.02, /*lo_open=*/true);
  // Positive but tiny steps would make step counts overflow (1e6 steps per simulated second).
  RequireInRange("step_s", step_s, 1e-6, 0.02);
  RequireInRange("gravity_m_s2", gravity_m_s2, 0.0, 100.0);
  RequireInRange("solver_iterations", solver_iterations, 1, 1000);
}

}  // namespace totalsim::sim
