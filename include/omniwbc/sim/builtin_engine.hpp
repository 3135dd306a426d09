#pragma once
// The built-in engine: the Plant (whole-body forward dynamics, semi-implicit Euler).
#include "omniwbc/sim/engine.hpp"
#include "omniwbc/sim/plant.hpp"

namespace omniwbc {

class BuiltinEngine final : public Engine {
 public:
  BuiltinEngine(ModelPtr model, const PlantConfig& config) : plant_(std::move(model), config) {}
  const char* name() const noexcept override { return "builtin"; }
  Status reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) noexcept override { return plant_.reset(q, qd); }
  Status step(const EngineInput& in) noexcept override {
    return plant_.step(in.tau, in.base_velocity, in.tau_ext, in.base_command_age);  // with the base command watchdog
  }
  const Eigen::VectorXd& q() const noexcept override { return plant_.q(); }
  const Eigen::VectorXd& qd() const noexcept override { return plant_.qd(); }
  long velocityClips() const noexcept override { return plant_.velocityClips(); }
  const Eigen::VectorXd* appliedTorque() const noexcept override { return &plant_.appliedTorque(); }
  const Plant& plant() const noexcept { return plant_; }

 private:
  Plant plant_;
};

}  // namespace omniwbc
