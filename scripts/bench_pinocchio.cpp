// Pinocchio C++ timings, the external yardstick for cojump's own benchmarks.
// Built and run by scripts/bench-pinocchio.sh; usage: bench_pinocchio URDF [FOOT_FRAME]
// Prints one JSON object; "us" holds the median time per call in microseconds, "us_min" the
// fastest repetition (less sensitive to a busy machine).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/cholesky.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/parsers/urdf.hpp"

using namespace pinocchio;

namespace {
constexpr int kStates = 1000;
constexpr int kPasses = 5;  // passes over all states per repetition -> 5000 calls
constexpr int kReps = 9;    // median over repetitions

double sink = 0;  // results are folded in here so the compiler cannot drop the calls

struct Timing {
  double median, min;
};

// Median and min over kReps of the mean time per call (us) of f(state index).
template <class F> Timing bench(F&& f) {
  for (int i = 0; i < kStates; ++i) f(i);  // warm caches and branch predictors
  std::vector<double> t;
  for (int r = 0; r < kReps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int p = 0; p < kPasses; ++p)
      for (int i = 0; i < kStates; ++i) f(i);
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / (kPasses * kStates));
  }
  std::sort(t.begin(), t.end());
  return {t[kReps / 2], t[0]};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s URDF [FOOT_FRAME]\n", argv[0]);
    return 2;
  }
  const std::string urdf_path = argv[1];
  const std::string foot = argc > 2 ? argv[2] : "FL_foot";

  Model model;
  pinocchio::urdf::buildModel(urdf_path, JointModelFreeFlyer(), model);
  Data data(model);
  if (!model.existFrame(foot, BODY)) {
    std::fprintf(stderr, "no BODY frame '%s' in %s\n", foot.c_str(), urdf_path.c_str());
    return 2;
  }
  const FrameIndex foot_id = model.getFrameId(foot, BODY);

  // The free-flyer translation is unbounded by default, which randomConfiguration rejects.
  model.lowerPositionLimit.head<3>().setConstant(-1.0);
  model.upperPositionLimit.head<3>().setConstant(1.0);
  std::srand(42);
  std::vector<Eigen::VectorXd> qs, vs, as, taus;
  for (int i = 0; i < kStates; ++i) {
    qs.push_back(randomConfiguration(model));
    vs.push_back(Eigen::VectorXd::Random(model.nv));
    as.push_back(Eigen::VectorXd::Random(model.nv));
    taus.push_back(Eigen::VectorXd::Random(model.nv));
  }
  Data::Matrix6x J(6, model.nv);

  // Guard against a miscompiled build (ABI/alignment mismatch with the wheel's libraries would
  // show up here first): ABA must agree with solving M qdd = tau - nle via CRBA + Cholesky.
  double err = 0;
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd b = taus[i] - rnea(model, data, qs[i], vs[i], Eigen::VectorXd::Zero(model.nv));
    crba(model, data, qs[i]);
    cholesky::decompose(model, data);
    cholesky::solve(model, data, b);
    err = std::max(err, (aba(model, data, qs[i], vs[i], taus[i]) - b).cwiseAbs().maxCoeff());
  }
  if (!(err < 1e-8)) {
    std::fprintf(stderr, "ABA disagrees with CRBA+Cholesky by %g: broken build?\n", err);
    return 1;
  }

  Timing fk = bench([&](int i) {
    forwardKinematics(model, data, qs[i], vs[i]);
    sink += data.oMi.back().translation()[0];
  });
  Timing rn = bench([&](int i) { sink += rnea(model, data, qs[i], vs[i], as[i])[0]; });
  Timing cr = bench([&](int i) { sink += crba(model, data, qs[i])(0, 0); });
  Timing crw = bench([&](int i) { sink += crba(model, data, qs[i], Convention::WORLD)(0, 0); });
  crba(model, data, qs[0]);  // decompose only reads data.M: one M is as good as any
  Timing ch = bench([&](int) { sink += cholesky::decompose(model, data)(0, 0); });
  Timing crch = bench([&](int i) {
    crba(model, data, qs[i]);
    sink += cholesky::decompose(model, data)(0, 0);
  });
  Timing ab = bench([&](int i) { sink += aba(model, data, qs[i], vs[i], taus[i])[0]; });
  Timing abw = bench(
    [&](int i) { sink += aba(model, data, qs[i], vs[i], taus[i], Convention::WORLD)[0]; });
  Timing jac = bench([&](int i) {
    computeJointJacobians(model, data, qs[i]);
    getFrameJacobian(model, data, foot_id, LOCAL_WORLD_ALIGNED, J);
    sink += J(0, 0);
  });

  // crba_world / aba_world are extras: the same algorithms with Convention::WORLD.
  std::printf("{\"tool\":\"pinocchio\",\"version\":\"%s\",\"urdf\":\"%s\","
              "\"nv\":%d,\"foot\":\"%s\",\"calls_per_rep\":%d,\"reps\":%d,\"aba_check_err\":%.3g",
              PINOCCHIO_VERSION, urdf_path.c_str(), model.nv, foot.c_str(),
              kPasses * kStates, kReps, err);
  const char* names[] = {"fk",  "rnea",     "crba",       "cholesky", "crba_cholesky",
                         "aba", "jacobian", "crba_world", "aba_world"};
  const Timing* ts[] = {&fk, &rn, &cr, &ch, &crch, &ab, &jac, &crw, &abw};
  for (int pick = 0; pick < 2; ++pick) {
    std::printf(",\"%s\":{", pick ? "us_min" : "us");
    for (int k = 0; k < 9; ++k)
      std::printf("%s\"%s\":%.4f", k ? "," : "", names[k], pick ? ts[k]->min : ts[k]->median);
    std::printf("}");
  }
  std::printf(",\"checksum\":%g}\n", sink);
  return 0;
}
