#include "motioncue/stages/actuator_stage.hpp"

#include <limits>

namespace motioncue::stages {

ActuatorStage::ActuatorStage(const platform::Geometry& geometry, double nominal_dt)
    : transform_(geometry), guard_(nominal_dt) {}

const platform::ActuatorOutput* ActuatorStage::step(double sample_time, std::uint64_t epoch,
                                                    const platform::Pose& pose, bool fault) {
  const auto dt = guard_.dt(sample_time, epoch);
  if (!dt) return nullptr;  // never step backwards
  if (fault) {  // not to be followed: a non-finite pose, which the transform refuses and holds
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return &transform_.step({Vec3::Constant(nan), Vec3::Constant(nan)}, *dt);
  }
  return &transform_.step(pose, *dt);
}

}  // namespace motioncue::stages
