#pragma once
// An experiment for the simulator (docs/scenario-format.md): the robot, the
// controller, the plant, the set-point trajectory, disturbances, sensor
// imperfections and the outputs. A scenario file may list variants (a sweep);
// each variant is the base scenario with some fields replaced, and is read
// into one Scenario of its own.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omniwbc/control/collision_reaction.hpp"
#include "omniwbc/control/controller_config.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/safety/safety_setup.hpp"
#include "omniwbc/sim/plant.hpp"
#include "omniwbc/sim/obstacle.hpp"
#include "omniwbc/sim/roller_model.hpp"

namespace omniwbc {

/// One leg of the set-point motion, relative to where the previous one ended.
struct TrajectorySegment {
  Vec3 offset = Vec3::Zero();            ///< translation of the task frame, in S
  Vec3 axis = Vec3::UnitZ();             ///< rotation axis, in S
  double angle = 0.0;                    ///< rad, about axis
  enum class Law { Trapezoid, Quintic, Step } law = Law::Trapezoid;
  double duration = 0.0;                 ///< 0 = as fast as the limits allow
  double accel_fraction = 0.25;
  PathLimits limits;
  double pause = 0.0;                    ///< s to hold the end pose before the next leg
};

/// A force and moment on a point of a link, in S, shaped in time (eq. 3.1's tau_ext = J^T F).
struct WrenchProfile {
  enum class Shape { Constant, Impulse, Trapezoid, Sampled } shape = Shape::Constant;
  std::string link;                      ///< body the wrench acts on
  int body = -1;
  Vec3 point = Vec3::Zero();             ///< in the body frame
  Vec6 wrench = Vec6::Zero();            ///< [force; moment] in S at full amplitude
  double start = 0.0, end = 0.0;         ///< s; Impulse: end = start + width
  double ramp = 0.0;                     ///< Trapezoid: rise and fall time, s
  std::vector<double> times;             ///< Sampled: strictly increasing, s
  std::vector<Vec6> samples;             ///< Sampled: wrench at each time (linear in between, 0 outside)
  /// An interaction the controller expects (a push it must comply with): no
  /// collision is detected while it acts; false: a collision to detect.
  bool expected = true;
  /// The wrench at time t.
  Vec6 at(double t) const noexcept;
};

/// Imperfect measurement of the state the controller sees.
struct SensorModel {
  double noise_q = 0.0, noise_qd = 0.0;  ///< standard deviation of white noise (m or rad, per s)
  double quantum_q = 0.0, quantum_qd = 0.0;  ///< resolution; 0 = none
  double delay = 0.0;                    ///< s, a whole number of plant steps
  bool differentiate_qd = false;         ///< qd from the backward difference of the measured q (as in Gazebo)
  unsigned seed = 1;
  /// s: a measurement older than this (a dropout, a frozen odometry: FaultEvent)
  /// is stale and the simulator holds the controller's safe output until a fresh
  /// one arrives (docs/reliability.md, "Faults in the loop").
  double stale_timeout = 0.02;
};

/// A fault in the loop (the scenario's faults:, docs/scenario-format.md; the
/// reactions in docs/reliability.md), the same on every engine: it acts on what
/// the controller receives (Sensor) or on the base command stream (Simulator).
struct FaultEvent {
  enum class Kind {
    Dropout,          ///< the chosen signals hold their last value (stale)
    FrozenOdometry,   ///< the base's pose and rates hold their last value
    Spike,            ///< spike_q / spike_qd added to one coordinate for one plant step
    BaseCommandLoss,  ///< no new base command reaches the engine (its watchdog stops the base)
    TorqueBias,       ///< bias added to the measured joint torques (the observer's input)
  } kind = Kind::Dropout;
  double start = 0.0, duration = 0.0;    ///< s: active on [start, start + duration)
  bool q = true, qd = true;              ///< Dropout: the signals that hold
  int joint = -1;                        ///< Spike: the coordinate (index in q)
  double spike_q = 0.0, spike_qd = 0.0;  ///< Spike: m or rad, m/s or rad/s
  double period = 0.0;                   ///< Spike: repeated every period s while active; 0: once at start
  Eigen::VectorXd bias;                  ///< TorqueBias: N m per coordinate (nv; base rows 0)
  bool active(double t) const noexcept { return t >= start && t < start + duration; }
};

/// Whether a fault of this kind is active at time t.
bool faultActive(const std::vector<FaultEvent>& faults, FaultEvent::Kind kind, double t) noexcept;

/// A person walking: positions in S at times, linear in between, held outside.
struct HumanPath {
  std::vector<double> times;
  std::vector<Vec3> positions;
  Vec3 at(double t) const noexcept;
};

/// The Safe Motion Unit in the loop (docs/safety.md): it scales the set
/// point's time law so every POI stays under its safety curve.
struct ScenarioSafety {
  bool enabled = false;
  SafetySetup setup;
  std::vector<HumanPath> humans;
};

/// What the simulator does when the controller detects a collision
/// (controller.observer.detection.reaction, docs/control.md).

struct ScenarioOutputs {
  double log_rate_hz = 200.0;            ///< CSV rows per simulated second
  bool plots = true;
  bool animation = true;
  double animation_fps = 30.0;
};

/// The MuJoCo engine's settings (docs/mujoco.md); used with --engine mujoco.
struct ScenarioMujoco {
  RollerModelOptions model;              ///< rollers, friction, wheel servos (timestep = plant.dt / substeps)
  int substeps = 1;                      ///< mj_step calls per plant step
  enum class BasePose { GroundTruth, Odometry } base_pose = BasePose::GroundTruth;
  double base_rate_hz = 100.0;           ///< base commands, unless controller.base.rate_hz is given
  double settle_time = 0.3;              ///< s on the floor, arm held, before t = 0
  bool frames = true;                    ///< render PNG frames of the scene for the report
  double frames_fps = 10.0;
  bool video = true;                     ///< and an MP4 if ffmpeg is installed
};

/// How the simulated robot differs from the controller's model (plant.chassis_error,
/// plant.payload in docs/scenario-format.md): the engine runs on the robot with
/// these changes, the controller and the Safe Motion Unit on the file's robot.
struct ModelError {
  double chassis_mass = 0.0;              ///< kg added to the chassis
  Vec3 chassis_com = Vec3::Zero();        ///< m added to the chassis COM, in V
  double payload_mass = 0.0;              ///< kg: a point mass carried by a frame's body
  int payload_frame = -1;                 ///< frame it is fixed to (-1: the tool frame)
  Vec3 payload_point = Vec3::Zero();      ///< its position in that frame, m
  bool any() const { return chassis_mass != 0.0 || !chassis_com.isZero(0.0) || payload_mass != 0.0; }
};

/// The robot the engine simulates: `nominal` with the error applied. Throws
/// omniwbc::Error naming the field when the chassis mass would not stay positive.
Model trueModel(const Model& nominal, const ModelError& error);

enum class EngineKind { Builtin, Mujoco };

struct Scenario {
  std::string name;                      ///< scenario name (the file's)
  std::string variant;                   ///< variant name ("" when there are none)
  std::string description;
  std::string source;                    ///< file it was read from
  std::string robot_path;                ///< "" = the embedded default robot
  ModelPtr model;                        ///< the robot it runs on (loaded once per file and robot by the loader)
  bool decouple_base = false;            ///< thesis 5.2.1 footnote 2: no base couplings
  double duration = 0.0;                 ///< simulated s
  Eigen::VectorXd q0, qd0;               ///< nv each
  ControllerConfig controller;
  double controller_rate_hz = 1000.0;    ///< the controller runs every plant_dt * k
  PlantConfig plant;
  ModelError model_error;                ///< the simulated robot against the controller's model
  double trajectory_start = 0.0;         ///< s before the first leg starts
  std::vector<TrajectorySegment> trajectory;
  std::vector<WrenchProfile> disturbances;
  std::vector<Obstacle> obstacles;  ///< MuJoCo only
  SensorModel sensors;
  std::vector<FaultEvent> faults;        ///< faults in the loop (docs/reliability.md)
  ScenarioSafety safety;
  CollisionReactionConfig reaction;  ///< controller.observer.detection.reaction (docs/collision.md)
  ScenarioOutputs outputs;
  ScenarioMujoco mujoco;
  EngineKind engine = EngineKind::Builtin;  ///< set by `omniwbc sim --engine`
  bool base_rate_given = false;
  /// controller.observer.detection.base_time_constant was in the file (else
  /// forEngine sets the engine's: plant.base_time_constant, or MuJoCo's wheel servo's).
  bool base_time_constant_given = false;          ///< controller.base.rate_hz was in the file
  /// "variant" or "name" when there is one variant.
  std::string label() const { return variant.empty() ? name : variant; }
};

/// The scenario as it runs on an engine: with MuJoCo the base commands go out
/// at mujoco.base_rate_hz unless the file set controller.base.rate_hz.
Scenario forEngine(Scenario scenario, EngineKind engine);
const char* toString(EngineKind engine) noexcept;

/// Removes the base couplings: the chassis COM onto the z axis of V, no
/// products of inertia, the arm mounted on that axis (thesis 5.2.1, footnote 2).
void decoupleBase(Model& model);

}  // namespace omniwbc
