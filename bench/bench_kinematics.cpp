// UR5 kinematics from the project's URDF: FK, geometric Jacobian, and damped-least-squares IK from
// a nearby seed (the control-loop case: every step seeds from the previous solution).
#include <random>

#include <benchmark/benchmark.h>

#include "vtla/core/kinematics.hpp"

namespace {

const vtla::KinematicChain& ur5() {
  static const vtla::KinematicChain chain =
      vtla::RobotModel::from_file(std::string(VTLA_SOURCE_DIR) + "/configs/robots/ur5.urdf").chain("tool0");
  return chain;
}

Eigen::VectorXd random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) q[i] = u(rng);
  return q;
}

void BM_ForwardKinematics(benchmark::State& state) {
  std::mt19937_64 rng(0);
  Eigen::VectorXd q = random_q(rng);
  for (auto _ : state) benchmark::DoNotOptimize(ur5().forward(q));
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  std::mt19937_64 rng(0);
  Eigen::VectorXd q = random_q(rng);
  for (auto _ : state) benchmark::DoNotOptimize(ur5().jacobian(q));
}
BENCHMARK(BM_Jacobian);

void BM_InverseKinematicsNearSeed(benchmark::State& state) {
  std::mt19937_64 rng(0);
  std::normal_distribution<double> n(0.0, 0.05);
  std::vector<std::pair<Eigen::Isometry3d, Eigen::VectorXd>> cases;
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd q = random_q(rng), seed = q;
    for (int j = 0; j < 6; ++j) seed[j] += n(rng);
    cases.emplace_back(ur5().forward(q), seed);
  }
  size_t i = 0, converged = 0;
  for (auto _ : state) {
    const auto& [target, seed] = cases[i++ % cases.size()];
    converged += ur5().inverse(target, seed).converged;
  }
  state.counters["converged"] = benchmark::Counter(double(converged) / double(state.iterations()));
}
BENCHMARK(BM_InverseKinematicsNearSeed)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
