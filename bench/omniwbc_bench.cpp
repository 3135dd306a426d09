// omniwbc_bench: omniwbc against KDL and MuJoCo on the same work, in one binary.
// Names: LIBRARY/QUANTITY/ROBOT. Run: ./build/omniwbc_bench (see README).
// Each omniwbc benchmark reports allocs_per_iter (heap allocations per call).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "bench_models.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "omniwbc/control/controller.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "peers/peers.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc::bench {
namespace {

struct State {
  Eigen::VectorXd q, qd;
};

State sampleState(const Model& m) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  State s{Eigen::VectorXd(m.nv), Eigen::VectorXd(m.nv)};
  for (int i = 0; i < m.nv; ++i) {
    s.q[i] = u(rng);
    s.qd[i] = u(rng);
  }
  if (m.nv > 6 && m.n_base == 3) s.q[6] = -1.5;  // Panda joint 4 within its limits
  if (m.n_base == 0 && m.nv > 3) s.q[3] = -1.5;
  return s;
}

const Model& robot(const std::string& name) {
  static const Model r10 = rbkairos10(), p7 = panda7(), c7 = pandaLikeChain(7), c14 = pandaLikeChain(14),
                     c28 = pandaLikeChain(28);
  if (name == "rbkairos10") return r10;
  if (name == "panda7") return p7;
  if (name == "chain7") return c7;
  if (name == "chain14") return c14;
  return c28;
}

void reportAllocs(benchmark::State& st, std::size_t allocs) {
  st.counters["allocs_per_iter"] = static_cast<double>(allocs) / static_cast<double>(st.iterations());
}

// ---------------------------------------------------------------- omniwbc
template <typename F>
void runOmniwbc(benchmark::State& st, const std::string& name, F&& work) {
  const Model& m = robot(name);
  Data d(m);
  const State s = sampleState(m);
  work(m, d, s);  // warm up
  const test::AllocationScope scope;
  for (auto _ : st) {
    work(m, d, s);
    benchmark::ClobberMemory();
  }
  reportAllocs(st, scope.count());
}

void omniwbcJacobian(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) {
    bench::ok(forwardKinematics(m, d, s.q));
    bench::ok(frameJacobian(m, d, m.tool_frame, d.J));
  });
}
void omniwbcJdotQd(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) {
    bench::ok(forwardKinematics(m, d, s.q, s.qd));
    bench::ok(frameJdotQd(m, d, m.tool_frame, s.qd, d.jdot_qd));
  });
}
void omniwbcMass(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) { bench::ok(crba(m, d, s.q)); });
}
void omniwbcBias(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) { bench::ok(nonLinearEffects(m, d, s.q, s.qd)); });
}
void omniwbcGravity(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) { bench::ok(gravityTorques(m, d, s.q)); });
}
void omniwbcAll(benchmark::State& st, std::string name) {
  runOmniwbc(st, name,
             [](const Model& m, Data& d, const State& s) { bench::ok(computeAllTerms(m, d, s.q, s.qd, m.tool_frame)); });
}
void omniwbcCoriolis(benchmark::State& st, std::string name) {
  runOmniwbc(st, name, [](const Model& m, Data& d, const State& s) { bench::ok(coriolisMatrix(m, d, s.q, s.qd)); });
}
void omniwbcTaskSpace(benchmark::State& st, std::string name) {
  const Model& m = robot(name);
  TaskSpace ts(m, Bodies::Whole);
  TaskSpaceOptions opt;
  opt.with_mu = false;
  runOmniwbc(st, name, [&](const Model& mm, Data& d, const State& s) {
    bench::ok(computeAllTerms(mm, d, s.q, s.qd, mm.tool_frame));
    bench::ok(computeTaskSpace(mm, d, mm.tool_frame, ts, opt));
  });
}

// One whole-body control cycle (model, task space, law, null space, admittance,
// limits) on the states a 1 kHz loop sees: a smooth motion of every joint
// sampled every 1 ms (2 s, then again); per-call times give the median and the
// 99th percentile (counters p50_us, p99_us), besides Google Benchmark's mean.
/// What runs beside the law: the default (the momentum observer, on in whole
/// mode), no observer, or the observer with collision detection fed measured torques.
enum class ObserverUse { Default, Off, Detection };

void omniwbcControllerStep(benchmark::State& st, std::string name, ObserverUse use) {
  const Model& m = robot(name);
  ControllerConfig c;
  c.mode = Bodies::Whole;
  c.posture.kp = Eigen::VectorXd::Constant(m.nv, 50);
  c.posture.kd = Eigen::VectorXd::Constant(m.nv, 10);
  if (use == ObserverUse::Off) c.observer.enabled = false;
  if (use == ObserverUse::Detection) {
    c.observer.detection = true;
    c.observer.detection_threshold = 1e6;  // timed without a detection latching
  }
  Controller ctl(shareModel(m), c);
  const Eigen::VectorXd tau_measured = Eigen::VectorXd::Constant(m.nv, 0.5);
  const State s0 = sampleState(m);
  std::vector<State> states(2000, s0);
  for (std::size_t k = 0; k < states.size(); ++k)
    for (int i = 0; i < m.nv; ++i) {
      const double w = 2.0 * M_PI * (0.5 + 0.1 * i), t = 1e-3 * static_cast<double>(k);
      states[k].q[i] += 0.3 * std::sin(w * t + i);
      states[k].qd[i] = 0.3 * w * std::cos(w * t + i);
    }
  Data d(m);
  bench::ok(forwardKinematics(m, d, s0.q));
  DesiredPose goal;
  goal.p = d.oMf[m.tool_frame].p + Vec3(0.05, 0.02, -0.03);
  goal.q = Eigen::Quaterniond(d.oMf[m.tool_frame].R);
  goal.v = Vec3(0.1, 0, 0);  // a moving target: the feed-forward runs
  bench::ok(ctl.update(s0.q, s0.qd, goal));
  std::vector<double> times;
  times.reserve(1 << 20);
  std::size_t k = 0;
  const test::AllocationScope scope;
  // Every 4th call is timed on its own for the percentiles (a sample of the
  // same sequence), so the two clock reads mostly stay out of the mean.
  for (auto _ : st) {
    const State& s = states[k % states.size()];
    if (use == ObserverUse::Detection) ctl.setMeasuredTorque(tau_measured);
    if ((k++ & 3) == 0 && times.size() < times.capacity()) {
      const auto t0 = std::chrono::steady_clock::now();
      bench::ok(ctl.update(s.q, s.qd, goal));
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    } else {
      bench::ok(ctl.update(s.q, s.qd, goal));
    }
    benchmark::DoNotOptimize(ctl.output().tau.data());
  }
  reportAllocs(st, scope.count());
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    st.counters["p50_us"] = times[times.size() / 2];
    st.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
  }
  if (ctl.output().status != Status::Ok) st.SkipWithError(toString(ctl.output().status));
}

// One step of the simulated robot (forward dynamics + semi-implicit Euler),
// against mj_step on the same model (slide x, slide y, hinge z, the arm).
void omniwbcPlantStep(benchmark::State& st, std::string name) {
  const Model& m = robot(name);
  PlantConfig pc;
  pc.base_drive = BaseDrive::Torque;
  Plant plant(shareModel(m), pc);
  const State s = sampleState(m);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Data d(m);
  bench::ok(gravityTorques(m, d, s.q));
  const Eigen::VectorXd tau = d.gravity;  // holds the robot: the state stays bounded
  bench::ok(plant.reset(s.q, zero));
  const test::AllocationScope scope;
  long k = 0;
  for (auto _ : st) {
    if (++k % 1000 == 0) bench::ok(plant.reset(s.q, zero));
    benchmark::DoNotOptimize(plant.step(tau, Eigen::Vector3d::Zero(), zero));
  }
  reportAllocs(st, scope.count());
}

// Algorithm 1 over the robot file's 8 POIs (tool, hand, elbow, wrist, four
// chassis corners), whole body moving, a person nearby so every POI is active,
// on the smooth 1 kHz state sequence of controller_step.
void omniwbcSafety8Poi(benchmark::State& st, std::string name) {
  const Model& m = robot(name);
  SafeMotionUnit smu(shareModel(m), m.points_of_interest, isoTs15066Curves());
  SafetyResponse res = smu.makeResponse();
  SafetyRequest req;
  req.moving = Bodies::Whole;
  req.twist << 0.3, 0.1, 0, 0, 0, 0.2;
  req.humans.resize(3, 1);
  req.humans.col(0) << 0.5, 0.5, 1.0;
  const State s0 = sampleState(m);
  std::vector<Eigen::VectorXd> qs(2000, s0.q);
  for (std::size_t k = 0; k < qs.size(); ++k)
    for (int i = 0; i < m.nv; ++i) qs[k][i] += 0.3 * std::sin(2.0 * M_PI * (0.5 + 0.1 * i) * 1e-3 * k + i);
  req.q = qs[0];
  bench::ok(smu.evaluate(req, res));
  std::size_t k = 0;
  const test::AllocationScope scope;
  for (auto _ : st) {
    req.q = qs[k++ % qs.size()];
    benchmark::DoNotOptimize(smu.evaluate(req, res));
  }
  reportAllocs(st, scope.count());
  if (res.status != Status::Ok) st.SkipWithError(toString(res.status));
}

// The whole-body scenario (scenarios/thesis/whole_body.yaml, the default
// variant) with the controller in the loop at 1 kHz: simulated seconds per
// wall second (counter real_time_factor), without and with the log; and the
// same closed around MuJoCo with mecanum rollers: one controller
// cycle and one mj_step of the 65-dof roller model per millisecond, base
// commands at 100 Hz, no frames rendered.
void simWholeBody(benchmark::State& st, bool record, EngineKind engine, bool euler) {
  const std::vector<Scenario> all = loadScenarios(OMNIWBC_SOURCE_DIR "/scenarios/thesis/whole_body.yaml");
  Scenario s = forEngine(all.front(), engine);
  if (euler) s.mujoco.model.integrator = RollerModelOptions::Integrator::Euler;
  Simulator sim(s, engine == EngineKind::Mujoco ? EngineFactory(makeMujocoEngine) : EngineFactory());
  double simulated = 0;
  for (auto _ : st) {
    const SimResult r = sim.run({}, record);
    if (!r.completed()) st.SkipWithError(r.message.c_str());
    simulated += r.end_time;
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

// ---------------------------------------------------------------- KDL
struct KdlSetup {
  KDL::Chain chain;
  KDL::JntArray q, qd;
  KDL::JntArrayVel qv;
  explicit KdlSetup(const Model& m) : chain(peers::kdlArmChain(m)), q(m.nv), qd(m.nv), qv(m.nv) {
    const State s = sampleState(m);
    q.data = s.q;
    qd.data = s.qd;
    qv.q = q;
    qv.qdot = qd;
  }
};

KdlSetup& kdl(const std::string& name) {
  static std::map<std::string, std::unique_ptr<KdlSetup>> cache;
  auto& e = cache[name];
  if (!e) e = std::make_unique<KdlSetup>(robot(name));
  return *e;
}

void kdlJacobian(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  KDL::ChainJntToJacSolver solver(k.chain);
  KDL::Jacobian J(k.chain.getNrOfJoints());
  for (auto _ : st) benchmark::DoNotOptimize(solver.JntToJac(k.q, J));
}
void kdlJdotQd(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  KDL::ChainJntToJacDotSolver solver(k.chain);
  KDL::Twist t;
  for (auto _ : st) benchmark::DoNotOptimize(solver.JntToJacDot(k.qv, t));
}
void kdlMass(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  KDL::ChainDynParam dyn(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntSpaceInertiaMatrix M(k.chain.getNrOfJoints());
  for (auto _ : st) benchmark::DoNotOptimize(dyn.JntToMass(k.q, M));
}
void kdlGravity(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  KDL::ChainDynParam dyn(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray g(k.chain.getNrOfJoints());
  for (auto _ : st) benchmark::DoNotOptimize(dyn.JntToGravity(k.q, g));
}
void kdlBias(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  KDL::ChainDynParam dyn(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray c(k.chain.getNrOfJoints()), g(k.chain.getNrOfJoints());
  for (auto _ : st) {
    dyn.JntToCoriolis(k.q, k.qd, c);
    benchmark::DoNotOptimize(dyn.JntToGravity(k.q, g));
  }
}
void kdlAll(benchmark::State& st, std::string name) {
  KdlSetup& k = kdl(name);
  const unsigned n = k.chain.getNrOfJoints();
  KDL::ChainDynParam dyn(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainFkSolverPos_recursive fk(k.chain);
  KDL::ChainJntToJacSolver jac(k.chain);
  KDL::ChainJntToJacDotSolver jacdot(k.chain);
  KDL::JntSpaceInertiaMatrix M(n);
  KDL::JntArray c(n), g(n);
  KDL::Jacobian J(n);
  KDL::Frame X;
  KDL::Twist t;
  for (auto _ : st) {
    fk.JntToCart(k.q, X);
    jac.JntToJac(k.q, J);
    jacdot.JntToJacDot(k.qv, t);
    dyn.JntToMass(k.q, M);
    dyn.JntToCoriolis(k.q, k.qd, c);
    benchmark::DoNotOptimize(dyn.JntToGravity(k.q, g));
  }
}

// ---------------------------------------------------------------- MuJoCo
peers::MujocoPeer& mujoco(const std::string& name) {
  static std::map<std::string, std::unique_ptr<peers::MujocoPeer>> cache;
  auto& e = cache[name];
  if (!e) {
    e = std::make_unique<peers::MujocoPeer>(robot(name));
    const State s = sampleState(robot(name));
    e->setState(s.q, s.qd);
  }
  return *e;
}
int toolSite(const peers::MujocoPeer& p, const Model& m) {
  return mj_name2id(p.m, mjOBJ_SITE, m.frames[m.tool_frame].name.c_str());
}

void mujocoJacobian(benchmark::State& st, std::string name) {
  auto& p = mujoco(name);
  const int site = toolSite(p, robot(name));
  std::vector<mjtNum> jp(3 * p.m->nv), jr(3 * p.m->nv);
  for (auto _ : st) {
    mj_kinematics(p.m, p.d);
    mj_comPos(p.m, p.d);
    mj_jacSite(p.m, p.d, jp.data(), jr.data(), site);
    benchmark::ClobberMemory();
  }
}
void mujocoMass(benchmark::State& st, std::string name) {
  auto& p = mujoco(name);
  for (auto _ : st) {
    mj_kinematics(p.m, p.d);
    mj_comPos(p.m, p.d);
    mj_crb(p.m, p.d);
    benchmark::ClobberMemory();
  }
}
void mujocoBias(benchmark::State& st, std::string name) {
  auto& p = mujoco(name);
  for (auto _ : st) {
    mj_kinematics(p.m, p.d);
    mj_comPos(p.m, p.d);
    mj_comVel(p.m, p.d);
    mj_rne(p.m, p.d, 0, p.d->qfrc_bias);
    benchmark::ClobberMemory();
  }
}
void mujocoAll(benchmark::State& st, std::string name) {
  auto& p = mujoco(name);
  const int site = toolSite(p, robot(name));
  std::vector<mjtNum> jp(3 * p.m->nv), jr(3 * p.m->nv);
  for (auto _ : st) {
    mj_kinematics(p.m, p.d);
    mj_comPos(p.m, p.d);
    mj_jacSite(p.m, p.d, jp.data(), jr.data(), site);
    mj_crb(p.m, p.d);
    mj_comVel(p.m, p.d);
    mj_rne(p.m, p.d, 0, p.d->qfrc_bias);
    benchmark::ClobberMemory();
  }
}

void mujocoPlantStep(benchmark::State& st, std::string name) {
  auto& p = mujoco(name);
  const State s = sampleState(robot(name));
  p.m->opt.timestep = 1e-3;
  long k = 0;
  for (auto _ : st) {
    if (k++ % 1000 == 0) {
      for (int i = 0; i < p.m->nv; ++i) {
        p.d->qpos[i] = s.q[i];
        p.d->qvel[i] = 0;
      }
    }
    mj_step(p.m, p.d);
    benchmark::ClobberMemory();
  }
}

void registerAll() {
  using Fn = void (*)(benchmark::State&, std::string);
  const std::pair<const char*, Fn> ours[] = {{"jacobian", omniwbcJacobian}, {"jdot_qd", omniwbcJdotQd},
                                             {"mass_matrix", omniwbcMass},  {"bias", omniwbcBias},
                                             {"gravity", omniwbcGravity},   {"model_all", omniwbcAll},
                                             {"coriolis_matrix", omniwbcCoriolis},
                                             {"task_space", omniwbcTaskSpace}};
  const std::pair<const char*, Fn> kdls[] = {{"jacobian", kdlJacobian}, {"jdot_qd", kdlJdotQd},
                                             {"mass_matrix", kdlMass},  {"bias", kdlBias},
                                             {"gravity", kdlGravity},   {"model_all", kdlAll}};
  const std::pair<const char*, Fn> mjs[] = {
      {"jacobian", mujocoJacobian}, {"mass_matrix", mujocoMass}, {"bias", mujocoBias}, {"model_all", mujocoAll}};
  for (const char* r : {"panda7", "rbkairos10", "chain7", "chain14", "chain28"}) {
    const std::string rn = r;
    const bool chain = rn.rfind("chain", 0) == 0;
    for (const auto& [q, f] : ours) {
      if (chain && std::string(q) != "mass_matrix" && std::string(q) != "bias" && std::string(q) != "model_all")
        continue;
      benchmark::RegisterBenchmark(("omniwbc/" + std::string(q) + "/" + rn).c_str(), f, rn);
    }
    if (rn == "rbkairos10") {
      benchmark::RegisterBenchmark("omniwbc/controller_step/rbkairos10", omniwbcControllerStep, rn, ObserverUse::Default);
      benchmark::RegisterBenchmark("omniwbc/controller_step_no_observer/rbkairos10", omniwbcControllerStep, rn,
                                   ObserverUse::Off);
      benchmark::RegisterBenchmark("omniwbc/controller_step_detection/rbkairos10", omniwbcControllerStep, rn,
                                   ObserverUse::Detection);
      benchmark::RegisterBenchmark("omniwbc/plant_step/rbkairos10", omniwbcPlantStep, rn);
      benchmark::RegisterBenchmark("omniwbc/safety_8poi/rbkairos10", omniwbcSafety8Poi, rn);
      benchmark::RegisterBenchmark("mujoco/plant_step/rbkairos10", mujocoPlantStep, rn);
      benchmark::RegisterBenchmark("omniwbc/sim_whole_body/rbkairos10", simWholeBody, false, EngineKind::Builtin, false)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("omniwbc/sim_whole_body_logged/rbkairos10", simWholeBody, true, EngineKind::Builtin, false)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("mujoco/sim_whole_body_rollers/rbkairos10", simWholeBody, false, EngineKind::Mujoco,
                                   false)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark("mujoco/sim_whole_body_rollers_euler/rbkairos10", simWholeBody, false,
                                   EngineKind::Mujoco, true)
          ->Unit(benchmark::kMillisecond);
    }
    if (rn != "rbkairos10")
      for (const auto& [q, f] : kdls) {
        if (chain && std::string(q) != "mass_matrix" && std::string(q) != "bias" && std::string(q) != "model_all")
          continue;
        benchmark::RegisterBenchmark(("kdl/" + std::string(q) + "/" + rn).c_str(), f, rn);
      }
    if (!chain)
      for (const auto& [q, f] : mjs) benchmark::RegisterBenchmark(("mujoco/" + std::string(q) + "/" + rn).c_str(), f, rn);
  }
}

}  // namespace
}  // namespace omniwbc::bench

int main(int argc, char** argv) {
  omniwbc::bench::registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
