#pragma once
// The built-in simulator (docs/simulator.md): the Plant (whole-body forward
// dynamics, semi-implicit Euler at plant.dt) with the Controller in the loop at
// its own rate (zero-order hold in between), the base driven only through the
// admittance interface and the base's low-level velocity loop, the scenario's
// external wrenches applied at their points, and the Sensor between them.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "omniwbc/control/controller.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/sim/engine.hpp"
#include "omniwbc/sim/metrics_accumulator.hpp"
#include "omniwbc/sim/plant.hpp"
#include "omniwbc/sim/scenario.hpp"
#include "omniwbc/sim/scenario_trajectory.hpp"
#include "omniwbc/sim/sensor.hpp"
#include "omniwbc/sim/sim_log.hpp"

namespace omniwbc {

struct SimResult {
  /// Completed; Diverged: the engine's state blew up during the run;
  /// ControllerFault: the controller gave its safe output at least once;
  /// StartRefused: the engine did not accept the start state (nothing ran);
  /// ModelFault: the model refused the true state (kinematics of the log,
  /// wrenches or the safety record; the message names the stage);
  /// Interrupted: the stop flag was set (Simulator::setStopFlag, e.g. Ctrl-C).
  enum class End { Completed, Diverged, ControllerFault, StartRefused, ModelFault, Interrupted } end = End::Completed;
  double end_time = 0;           ///< simulated s reached
  std::string message;           ///< why it ended early: the time, the status and the state
  long safe_output_cycles = 0;   ///< controller cycles that gave the safe output
  std::uint32_t limits = 0;      ///< every LimitFlag raised during the run
  long velocity_clips = 0;       ///< plant steps in which an arm joint hit its speed limit
  long safety_faults = 0;        ///< Safe Motion Unit cycles that refused their input (scaling 0 then)
  long safety_stop_cycles = 0;   ///< controller cycles held by the Safe Motion Unit's protective stop
  /// Controller cycles held at the safe output because a measurement was older
  /// than sensors.stale_timeout (a dropout or a frozen odometry, docs/reliability.md).
  long stale_sensor_cycles = 0;
  /// With collision detection (controller.observer.detection): when the first
  /// collision was detected (s, < 0: none) and the joint whose link it isolated.
  double collision_time = -1;
  int collision_joint = -1;
  /// The largest max_i |r_i| / threshold_i outside declared interactions: the
  /// residual's floor against the thresholds (< 1: no detection).
  double max_residual_ratio = 0;
  /// The reaction that ran (controller.observer.detection.reaction), when it
  /// started (s, < 0: never) and the estimated external wrench at the task frame
  /// at the detection ([force; moment], S).
  CollisionReactionConfig::Kind reaction = CollisionReactionConfig::Kind::None;
  double reaction_time = -1;
  Vec6 collision_wrench = Vec6::Zero();
  /// Contacts with the scenario's obstacles (MuJoCo): the first contact (s, < 0:
  /// none), the largest total normal force (N) and when, the work the robot
  /// did on them (J), when the robot came to rest after the first contact (s,
  /// < 0: not within the run) and which obstacle was touched first.
  double contact_time = -1, peak_contact_force = 0, peak_contact_time = -1, contact_energy = 0, rest_time = -1;
  int contact_obstacle = -1, contact_body = -1;  ///< the first contact's obstacle and robot body
  double wall_seconds = 0;
  bool completed() const { return end == End::Completed; }
};

/// "completed", "diverged", "controller_fault", "start_refused", "model_fault" or "interrupted".
const char* toString(SimResult::End end) noexcept;

/// Makes the physics for a scenario (omniwbc_mujoco provides makeMujocoEngine).
using EngineFactory = std::function<std::unique_ptr<Engine>(const ModelPtr&, const Scenario&)>;

class Simulator {
 public:
  /// Builds the engine (the built-in Plant unless a factory is given), the
  /// controller and the trajectory; throws omniwbc::Error if the scenario does
  /// not fit the model or the engine cannot be built.
  Simulator(ModelPtr model, const Scenario& scenario, const EngineFactory& engine = {});
  /// The same on the scenario's own model (Scenario::model, set by the loader).
  explicit Simulator(const Scenario& scenario, const EngineFactory& engine = {});

  /// Runs the whole scenario. progress(fraction) is called about every 1 %.
  /// record = false skips the log and the metrics (for benchmarks).
  SimResult run(const std::function<void(double)>& progress = {}, bool record = true);

  /// The in-memory log: every plant step while it fits in the log budget, then
  /// thinned (SimLog::max_rows); the metrics and on_record see every step.
  const SimLog& log() const { return log_; }
  /// The bytes the in-memory log may take (default kDefaultLogBudget; 0: no bound).
  void setLogBudget(std::size_t bytes) { log_budget_ = bytes; }
  static constexpr std::size_t kDefaultLogBudget = std::size_t{512} << 20;  // 512 MiB
  /// The figures read off every row of the last recorded run (computeMetrics reads them).
  const MetricsAccumulator& metricsAccumulator() const { return metrics_; }
  /// Checked at every plant step: once set, the run ends after recording that
  /// step, as End::Interrupted (the CLI sets it on SIGINT / SIGTERM).
  void setStopFlag(const std::atomic<bool>* stop) { stop_ = stop; }
  const Scenario& scenario() const { return scenario_; }
  const Model& model() const { return model_; }
  const ModelPtr& modelPtr() const { return owner_; }
  int taskFrame() const { return controller_.config().frame; }
  const ScenarioTrajectory& trajectory() const { return *trajectory_; }
  Engine& engine() { return *engine_; }
  const Engine& engine() const { return *engine_; }
  /// Called after every recorded row with the time (the MuJoCo engine renders frames from it).
  std::function<void(double)> on_row;
  /// Called with every recorded row (log().width values, in log().names order)
  /// as it is made, at every plant step: a log written as the run goes.
  std::function<void(const double* row)> on_record;

 private:
  void externalTorques(double t);
  void recordRow(double t, const DesiredPose& desired);

  Simulator(const Model& model, ModelPtr owner, const Scenario& scenario, const EngineFactory& engine);
  ModelPtr owner_;
  const Model& model_;
  Scenario scenario_;
  Controller controller_;
  std::unique_ptr<Engine> engine_;
  std::vector<AppliedWrench> wrenches_;  // this instant's disturbances
  std::size_t n_wrenches_ = 0;
  Sensor sensor_;
  std::unique_ptr<ScenarioTrajectory> trajectory_;
  Data truth_;  // kinematics of the true state (poses, wrench Jacobians): call updateTruth() first
  bool truth_current_ = false;
  void updateTruth();  // truth_ at the engine's present state, once per step
  // The first failure of a model algorithm on the true state (ends the run).
  Status fault_ = Status::Ok;
  const char* fault_stage_ = "";
  bool check(Status s, const char* stage) noexcept {
    if (s != Status::Ok && fault_ == Status::Ok) {
      fault_ = s;
      fault_stage_ = stage;
    }
    return s == Status::Ok;
  }
  SimLog log_;
  std::vector<double> row_;  // this step's row, before it goes to the log, the metrics and on_record
  MetricsAccumulator metrics_;
  std::size_t log_budget_ = kDefaultLogBudget;
  const std::atomic<bool>* stop_ = nullptr;
  Eigen::VectorXd tau_ext_, tau_one_, tau_hold_;
  Matrix6X J_;
  Eigen::Vector3d base_cmd_hold_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd wheel_cmd_hold_;
  Vec6 wrench_task_ = Vec6::Zero();  // the disturbance wrench at the task point, S
  Vec6 wrench_total_ = Vec6::Zero(); // the sum of the disturbances at this instant, S
  // The Safe Motion Unit and the time-law relaxation it drives.
  std::unique_ptr<SafeMotionUnit> smu_;
  SafetyRequest smu_request_;
  SafetyResponse smu_response_;
  TimeScaling clock_;
  double desired_speed_scale_ = 1.0;
  long safety_faults_ = 0;
  bool protective_stop_ = false;  // the controller is held by the unit's protective stop
  bool stale_hold_ = false;       // the controller is held because a measurement is stale
  double base_cmd_time_ = 0;      // when the engine last received a base command (a lost stream: earlier)
  bool use_clock_ = false;        // the set point runs on clock_ (the Safe Motion Unit, or a stop reaction)
  bool reaction_stop_ = false;    // a collision was detected: the clock goes to rest
  CollisionReaction reaction_;    // reflex or retract: owns the set point once triggered
  void reactToCollision(double t, SimResult& res, const DesiredPose& desired);
  void recordCollision(double* row);
  void watchContacts(double t, SimResult& res);
  double rest_since_ = -1;        // the robot is at rest since this time (after a contact)
  double expected_until_ = -1;    // an expected disturbance acted until this time (+ the observer's lag)
  void safetyStep(double t, const DesiredPose& nominal);
  void recordSafety(double* row, double t);
  void clampWithinThreshold();
};

}  // namespace omniwbc
