# Type stubs of the omniwbc module (docs/python.md). Arrays are float64
# numpy arrays; "ArrayLike" inputs are converted (ints become floats) and
# their shapes checked (ValueError names the argument and the shape).
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
FrameRef = Union[int, str]

__version__: str
has_mujoco: bool

class Error(RuntimeError): ...
class StatusError(RuntimeError): ...

class Status:
    Ok: Status
    InvalidSize: Status
    NonFinite: Status
    UnknownIndex: Status
    Singular: Status
    NotAvailable: Status
    NotUnitQuaternion: Status
    OutOfRange: Status

class Bodies:
    Base: Bodies
    Arm: Bodies
    Whole: Bodies

class DampingDesign:
    Factorization: DampingDesign
    DoubleDiagonalization: DampingDesign

class ArmInterface:
    Torque: ArmInterface
    Velocity: ArmInterface
    Position: ArmInterface

class TimeLaw:
    Trapezoid: TimeLaw
    Quintic: TimeLaw

class BaseDrive:
    Velocity: BaseDrive
    Torque: BaseDrive
    Locked: BaseDrive

class BodyRegion:
    skull: BodyRegion
    face: BodyRegion
    neck: BodyRegion
    back: BodyRegion
    chest: BodyRegion
    abdomen: BodyRegion
    pelvis: BodyRegion
    upper_arm: BodyRegion
    lower_arm: BodyRegion
    hand: BodyRegion
    thigh: BodyRegion
    lower_leg: BodyRegion

class ContactPrimitive:
    any: ContactPrimitive
    sphere: ContactPrimitive
    edge: ContactPrimitive
    wedge: ContactPrimitive
    flat: ContactPrimitive

class SmuRow:
    VehiclePoiVehicleMoves: SmuRow
    VehiclePoiArmMoves: SmuRow
    VehiclePoiBothMove: SmuRow
    ArmPoiArmMoves: SmuRow
    ArmPoiVehicleMoves: SmuRow
    ArmPoiBothMove: SmuRow

class Model:
    name: str
    source: str
    nv: int
    n_base: int
    n_arm: int
    joint_names: List[str]
    body_names: List[str]
    frame_names: List[str]
    parent: List[int]
    gravity: Array
    base_height: float
    vehicle_frame: int
    arm_base_frame: int
    flange_frame: int
    tool_frame: int
    n_wheels: int
    wheel_matrix: Array
    mass: float
    lower_limits: Array
    upper_limits: Array
    torque_limits: Array
    def inertia(self, body: FrameRef) -> Tuple[float, Array, Array]: ...
    def frame_id(self, name: str) -> int: ...
    def body_id(self, name: str) -> int: ...

class Data:
    def __init__(self, model: Model) -> None: ...
    M: Array
    C: Array
    bias: Array
    gravity: Array
    tau: Array
    qdd: Array
    J: Array
    jdot_qd: Array

def load_robot(path: str) -> Model: ...
def load_robot_yaml(text: str, source_name: str = ...) -> Model: ...
def load_robot_urdf(text: str, source_name: str = ...) -> Model: ...
def default_robot() -> Model: ...
def arm_only(model: Model) -> Model: ...
def export_urdf(model: Model) -> str: ...
def export_mjcf(model: Model) -> str: ...
def check(model: Model, data: Data) -> Status: ...

def forward_kinematics(model: Model, data: Data, q: ArrayLike, qd: Optional[ArrayLike] = ...) -> None: ...
def frame_pose(model: Model, data: Data, frame: FrameRef) -> Array: ...
def frame_jacobian(model: Model, data: Data, frame: FrameRef, local: bool = ...) -> Array: ...
def point_jacobian(model: Model, data: Data, body: FrameRef, point: ArrayLike) -> Array: ...
def frame_jdot_qd(model: Model, data: Data, frame: FrameRef, qd: ArrayLike) -> Array: ...
def crba(model: Model, data: Data, q: ArrayLike) -> Array: ...
def mass_matrix(model: Model, data: Data, q: ArrayLike) -> Array: ...
def rnea(model: Model, data: Data, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array: ...
def non_linear_effects(model: Model, data: Data, q: ArrayLike, qd: ArrayLike) -> Array: ...
def gravity(model: Model, data: Data, q: ArrayLike) -> Array: ...
def coriolis_matrix(model: Model, data: Data, q: ArrayLike, qd: ArrayLike) -> Array: ...
def forward_dynamics(model: Model, data: Data, q: ArrayLike, qd: ArrayLike, tau: ArrayLike,
                     tau_ext: Optional[ArrayLike] = ...) -> Array: ...
def compute_all_terms(model: Model, data: Data, q: ArrayLike, qd: ArrayLike, frame: Optional[FrameRef] = ...) -> None: ...
def wrench_torques(model: Model, data: Data, body: FrameRef, point: ArrayLike, wrench: ArrayLike) -> Array: ...

class TaskSpaceOptions:
    def __init__(self) -> None: ...
    damping: float
    threshold: float

class TaskSpace:
    def __init__(self, model: Model, bodies: Bodies = ...) -> None: ...
    bodies: Bodies
    offset: int
    n: int
    Lambda: Array
    mu: Array
    Jbar: Array
    N: Array
    J: Array
    condition: float
    regularised: bool

def task_space(model: Model, data: Data, frame: Optional[FrameRef], ts: TaskSpace, q: ArrayLike, qd: ArrayLike,
               options: Optional[TaskSpaceOptions] = ...) -> Tuple[Array, Array, Array, Array]: ...
def reflected_mass(model: Model, data: Data, body: FrameRef, point: ArrayLike, u: ArrayLike, ts: TaskSpace,
                   q: ArrayLike) -> float: ...
def wheel_matrix(model: Model, phi: float) -> Array: ...
def wheel_speeds_from_body_twist(model: Model, twist_V: ArrayLike) -> Array: ...
def body_twist_from_wheel_speeds(model: Model, wheel_speeds: ArrayLike) -> Array: ...

class DesiredPose:
    def __init__(self, p: ArrayLike = ..., q: ArrayLike = ...) -> None: ...
    @staticmethod
    def from_matrix(X: ArrayLike) -> DesiredPose: ...
    p: Array
    q: Array
    v: Array
    w: Array
    a: Array
    alpha: Array

class PoseError:
    x: Array
    xd: Array
    v_t: Array
    vd_t: Array
    R_SD: Array

class ImpedanceGains:
    def __init__(self) -> None: ...
    K: Array
    xi: Array
    design: DampingDesign

class PostureGains:
    def __init__(self) -> None: ...
    enabled: bool
    q_desired: Array
    kp: Array
    kd: Array
    base_follows_task: bool

class InertiaShaping:
    def __init__(self) -> None: ...
    enabled: bool
    Lambda_d: Array

class BaseCommandLimits:
    def __init__(self) -> None: ...
    v_max: Array
    a_max: Array
    lead_max: Array

class ObserverConfig:
    def __init__(self) -> None: ...
    enabled: Optional[bool]
    gain: float
    feed_base: bool
    wrench_damping: float
    detection: bool
    thresholds: Array
    detection_threshold: float
    detection_hold: int
    base_threshold: float
    base_time_constant: float

class ControllerConfig:
    def __init__(self, mode: Bodies = ..., dt: float = ..., K: Optional[ArrayLike] = ...) -> None: ...
    mode: Bodies
    frame: int
    dt: float
    impedance: ImpedanceGains
    K: Array
    xi: Array
    feed_forward: bool
    posture: PostureGains
    shaping: InertiaShaping
    task_space: TaskSpaceOptions
    base_limits: BaseCommandLimits
    base_virtual_damping: Array
    base_decimation: int
    arm_interface: ArmInterface
    limit_torque: bool
    limit_torque_rate: bool
    observer: ObserverConfig

class ControllerOutput:
    tau: Array
    base_acceleration: Array
    base_velocity: Array
    base_twist: Array
    wheel_speeds: Array
    arm_velocity: Array
    arm_position: Array
    error: PoseError
    status: Status
    fault: str
    fault_index: int
    limits: int
    condition: float
    safe_output: bool
    external_wrench: Array
    external_wrench_valid: bool
    collision: bool
    collision_joint: int
    collision_ratio: float

class Controller:
    def __init__(self, model: Model, config: ControllerConfig) -> None: ...
    def update(self, q: ArrayLike, qd: ArrayLike, desired: DesiredPose,
               wrench_ext: Optional[ArrayLike] = ...) -> Status: ...
    output: ControllerOutput
    def reset(self, q: ArrayLike, qd: ArrayLike) -> None: ...
    def set_posture(self, q_desired: ArrayLike) -> None: ...
    def set_stiffness(self, K: ArrayLike) -> None: ...
    def base_reference_rate(self, desired: DesiredPose) -> Array: ...
    config: ControllerConfig
    damping: Array
    def set_measured_torque(self, tau: ArrayLike) -> None: ...
    def set_expected_interaction(self, expected: bool) -> None: ...
    def clear_collision(self) -> None: ...
    base_brake: bool
    def back_off_base(self, displacement: ArrayLike, speed: float) -> None: ...
    backing_off: bool

class ReactionKind:
    None_: ReactionKind
    Stop: ReactionKind
    Reflex: ReactionKind
    Retract: ReactionKind

class CollisionReactionConfig:
    def __init__(self) -> None: ...
    kind: ReactionKind
    stop_rate: float
    stiffness_floor: float
    reflex_damping: Array
    max_speed: float
    retract_distance: float
    retract_time: float
    min_force: float
    base_back_off: float
    base_back_off_speed: float

class CollisionReaction:
    def __init__(self, config: CollisionReactionConfig) -> None: ...
    def trigger(self, X: ArrayLike, v_desired: ArrayLike, wrench: ArrayLike) -> None: ...
    def step(self, dt: float, rate: float, wrench: ArrayLike, valid: bool = ...) -> DesiredPose: ...
    active: bool
    desired: DesiredPose
    nominal: DesiredPose
    stiffness_scale: float
    direction: Array
    def reset(self) -> None: ...

class PathLimits:
    def __init__(self, v_max: float = ..., a_max: float = ..., w_max: float = ..., alpha_max: float = ...) -> None: ...
    v_max: float
    a_max: float
    w_max: float
    alpha_max: float

class PathPoint:
    s: float
    sd: float
    sdd: float

class PoseTrajectory:
    def __init__(self, p0: ArrayLike, p1: ArrayLike, q0: ArrayLike = ..., q1: ArrayLike = ..., law: TimeLaw = ...,
                 duration: float = ..., accel_fraction: float = ..., limits: PathLimits = ...) -> None: ...
    duration: float
    path_length: float
    rotation_angle: float
    def law(self, t: float) -> PathPoint: ...
    @overload
    def at(self, t: float) -> DesiredPose: ...
    @overload
    def at(self, point: PathPoint) -> DesiredPose: ...

class TimeScaling:
    def __init__(self, max_rate_change: float = ...) -> None: ...
    def reset(self, tau: float = ..., rate: float = ...) -> None: ...
    def step(self, dt: float, s: float) -> None: ...
    def clamp_rate(self, max_rate: float) -> None: ...
    def apply(self, trajectory: PoseTrajectory) -> PathPoint: ...
    tau: float
    rate: float
    rate_dot: float

class PlantConfig:
    def __init__(self) -> None: ...
    dt: float
    base_drive: BaseDrive
    base_time_constant: float
    torque_limits: bool
    velocity_limits: bool
    divergence_speed: float

class Plant:
    def __init__(self, model: Model, config: PlantConfig = ...) -> None: ...
    def reset(self, q: ArrayLike, qd: ArrayLike) -> None: ...
    def step(self, tau: ArrayLike, base_velocity: ArrayLike, tau_ext: Optional[ArrayLike] = ...) -> Status: ...
    q: Array
    qd: Array
    time: float

class PointOfInterest:
    def __init__(self) -> None: ...
    name: str
    body: int
    point: Array
    direction: Array
    along_motion: bool
    primitive: ContactPrimitive
    size: float
    region: BodyRegion

def points_of_interest(model: Model) -> List[PointOfInterest]: ...

class SafetyCurve:
    @staticmethod
    def iso(region: Union[str, BodyRegion], transient_factor: float = ...) -> SafetyCurve: ...
    @staticmethod
    def table(masses: Sequence[float], speeds: Sequence[float]) -> SafetyCurve: ...
    @overload
    def speed(self, mass: float) -> float: ...
    @overload
    def speed(self, masses: ArrayLike) -> Array: ...
    name: str
    region: BodyRegion
    primitive: ContactPrimitive
    source: str

class SafetyCurveSet:
    def __init__(self) -> None: ...
    def add(self, curve: SafetyCurve) -> None: ...
    def find(self, primitive: ContactPrimitive, region: BodyRegion) -> Optional[SafetyCurve]: ...
    curves: List[SafetyCurve]

def iso_ts_15066_curves(transient_factor: float = ...) -> SafetyCurveSet: ...
def load_safety_curves(path: str) -> SafetyCurveSet: ...

class SafetyConfig:
    def __init__(self) -> None: ...
    distance_threshold: float
    hysteresis: float
    approach_speed: float
    max_rate_change: float
    reference_frame: int
    speed_margin: float
    still_speed: float
    measured_rate_floor: float
    use_measured: bool
    stop_ratio: float
    release_ratio: float
    lookahead: float

class SafetyRequest:
    def __init__(self) -> None: ...
    q: Array
    twist: Array
    moving: Bodies
    humans: Array
    base_rates: Array
    measured_rates: Array
    time_rate: float

class PoiReport:
    row: SmuRow
    reflected_mass: float
    v_safe: float
    v_u: float
    v_predicted: float
    v_measured: float
    measured_velocity: Array
    lookahead: float
    worst_case_direction: bool
    scaling: float
    distance: float
    active: bool
    within_threshold: bool
    position: Array
    velocity: Array
    direction: Array
    status: Status

class SafetyResponse:
    status: Status
    scaling: float
    safe_twist: Array
    limiting_poi: int
    protective_stop: bool
    pois: List[PoiReport]

class SafeMotionUnit:
    def __init__(self, model: Model, pois: Optional[List[PointOfInterest]] = ..., curves: Optional[SafetyCurveSet] = ...,
                 config: SafetyConfig = ...) -> None: ...
    def evaluate(self, request: SafetyRequest) -> SafetyResponse: ...
    def reset(self) -> None: ...
    pois: List[PointOfInterest]
    config: SafetyConfig

class SafetyCheck:
    model: Model
    pois: List[PointOfInterest]
    curves: SafetyCurveSet
    config: SafetyConfig
    request: SafetyRequest

def load_safety_check(path: str) -> SafetyCheck: ...
def identify_com(path: str) -> Dict[str, Any]: ...
def identify_com_yaml(text: str, source_name: str = ...) -> Dict[str, Any]: ...
def identify_com_arrays(contacts: ArrayLike, phases: List[Dict[str, Any]], scale_resolution: float = ...,
                        scale_deviation: float = ..., subtract: List[Dict[str, Any]] = ..., mc_samples: int = ...,
                        seed: int = ..., radii: List[float] = ...,
                        contact_model: str = ...) -> Dict[str, Any]: ...
def inertial_regressor(model: Model, data: Data, body: FrameRef, X: ArrayLike, q: ArrayLike, qd: ArrayLike,
                       qdd: ArrayLike) -> Array: ...
def inertia_parameters(mass: float, com: ArrayLike, I_com: ArrayLike) -> Array: ...

class Scenario:
    name: str
    variant: str
    label: str
    description: str
    source: str
    duration: float
    q0: Array
    qd0: Array
    controller: ControllerConfig
    plant: PlantConfig
    model: Model

def load_scenarios(path: str) -> List[Scenario]: ...
def load_scenario(path: str, variant: str = ...) -> Scenario: ...

class SimResult:
    end: str
    end_time: float
    message: str
    safe_output_cycles: int
    safety_faults: int
    stale_sensor_cycles: int
    limits: int
    velocity_clips: int
    wall_seconds: float
    completed: bool

class Simulator:
    def __init__(self, scenario: Scenario, engine: str = ...) -> None: ...
    def run(self, record: bool = ...) -> SimResult: ...
    engine: str
    scenario: Scenario
    model: Model
    log_names: List[str]
    log: Array
    def log_columns(self) -> Dict[str, Array]: ...
    def metrics(self) -> Dict[str, Any]: ...
    def set_log_budget(self, bytes: int) -> None: ...
    log_stride: int
