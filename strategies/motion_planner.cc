#include "strategies/motion_planner.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

namespace ihm::strategies {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Pose PoseOf(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const auto& r = s->rotation();
  return Pose(Eigen::Vector3d(s->getX(), s->getY(), s->getZ()),
              Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized());
}

void SetState(ob::State* state, const Pose& X) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(X.translation().x(), X.translation().y(), X.translation().z());
  const Eigen::Quaterniond& q = X.rotation();
  s->rotation().w = q.w();
  s->rotation().x = q.x();
  s->rotation().y = q.y();
  s->rotation().z = q.z();
}

// Uniform SE(3) samples from the plan's own generator, so that a trial's path does not depend on
// what else the process planned before.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const ob::RealVectorBounds& bounds, std::uint64_t seed)
      : ob::StateSampler(space), bounds_(bounds), rng_(seed) {}

  void sampleUniform(ob::State* state) override {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i)
      p[i] = bounds_.low[i] + unit(rng_) * (bounds_.high[i] - bounds_.low[i]);
    // Shoemake's uniform rotation.
    const double u1 = unit(rng_), u2 = 2 * M_PI * unit(rng_), u3 = 2 * M_PI * unit(rng_);
    const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(u3), std::sqrt(1 - u1) * std::sin(u2),
                               std::sqrt(1 - u1) * std::cos(u2), std::sqrt(u1) * std::sin(u3));
    SetState(state, Pose(p, q));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    std::normal_distribution<double> normal(0.0, distance / 2);
    const Pose X = PoseOf(near);
    const Eigen::Vector3d axis(normal(rng_), normal(rng_), normal(rng_));
    const Eigen::Vector3d p =
        X.translation() + Eigen::Vector3d(normal(rng_), normal(rng_), normal(rng_));
    const double angle = axis.norm();
    const Eigen::Quaterniond turn = angle > 1e-12
                                        ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis / angle))
                                        : Eigen::Quaterniond::Identity();
    SetState(state, Pose(p, (turn * X.rotation()).normalized()));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    sampleUniformNear(state, mean, 2 * stddev);
  }

 private:
  ob::RealVectorBounds bounds_;
  std::mt19937_64 rng_;
};

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  return Pose(a.translation() + s * (b.translation() - a.translation()),
              a.rotation().slerp(s, b.rotation()));
}

}  // namespace

bool BoxesOverlap(const Box& a, const Box& b, double clearance_m) {
  const Eigen::Matrix3d A = a.X_FB.rotation().toRotationMatrix(),
                        B = b.X_FB.rotation().toRotationMatrix();
  const Eigen::Vector3d ha = a.size_m / 2 + Eigen::Vector3d::Constant(clearance_m / 2);
  const Eigen::Vector3d hb = b.size_m / 2 + Eigen::Vector3d::Constant(clearance_m / 2);
  const Eigen::Vector3d d = b.X_FB.translation() - a.X_FB.translation();
  auto separated_along = [&](const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (n < 1e-9) return false;
    const Eigen::Vector3d u = axis / n;
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += ha[i] * std::abs(u.dot(A.col(i)));
      rb += hb[i] * std::abs(u.dot(B.col(i)));
    }
    return std::abs(d.dot(u)) > ra + rb;
  };
  for (int i = 0; i < 3; ++i) {
    if (separated_along(A.col(i)) || separated_along(B.col(i))) return false;
    for (int j = 0; j < 3; ++j) {
      if (separated_along(A.col(i).cross(B.col(j)))) return false;
    }
  }
  return true;
}

bool LoadCollides(const Pose& X_WH, const std::vector<Box>& load_H,
                  const std::vector<Box>& obstacles_W, double clearance_m) {
  for (const Box& part : load_H) {
    const Box part_W{X_WH * part.X_FB, part.size_m};
    for (const Box& obstacle : obstacles_W) {
      if (BoxesOverlap(part_W, obstacle, clearance_m)) return true;
    }
  }
  return false;
}

bool MotionClear(const Pose& a, const Pose& b, const std::vector<Box>& load_H,
                 const std::vector<Box>& obstacles_W, const MotionPlanOptions& options) {
  const double length =
      (b.translation() - a.translation()).norm() + 0.1 * a.rotation().angularDistance(b.rotation());
  const int steps = std::max(1, static_cast<int>(std::ceil(length / options.check_step_m)));
  for (int i = 0; i <= steps; ++i) {
    if (LoadCollides(Interpolate(a, b, double(i) / steps), load_H, obstacles_W,
                     options.clearance_m))
      return false;
  }
  return true;
}

MotionPlan PlanHandMotion(const Pose& start, const Pose& goal, const std::vector<Box>& load_H,
                          const std::vector<Box>& obstacles_W, const MotionPlanOptions& options) {
  MotionPlan plan;
  if (LoadCollides(start, load_H, obstacles_W, options.clearance_m)) {
    plan.why = "the hand's start is within the clearance of an obstacle";
    return plan;
  }
  if (LoadCollides(goal, load_H, obstacles_W, options.clearance_m)) {
    plan.why = "the hand's goal is within the clearance of an obstacle";
    return plan;
  }
  if (MotionClear(start, goal, load_H, obstacles_W, options)) {
    plan.solved = true;
    plan.waypoints_WH = {start, goal};
    return plan;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);  // OMPL logs every plan at the info level
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, std::min(start.translation()[i], goal.translation()[i]) - options.margin_m);
    bounds.setHigh(i, std::max(start.translation()[i], goal.translation()[i]) + options.margin_m);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [bounds, seed = options.seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
        return std::make_shared<SeededSampler>(s, bounds, seed);
      });
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* state) {
    return !LoadCollides(PoseOf(state), load_H, obstacles_W, options.clearance_m);
  });
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      options.check_step_m / std::max(1e-6, space->getMaximumExtent()));
  ob::ScopedState<ob::SE3StateSpace> from(space), to(space);
  SetState(from.get(), start);
  SetState(to.get(), goal);
  setup.setStartAndGoalStates(from, to);
  auto planner = std::make_shared<og::RRTConnect>(setup.getSpaceInformation());
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // no random pivots
  setup.setPlanner(planner);
  int iterations = 0;
  const ob::PlannerTerminationCondition stop = ob::plannerOrTerminationCondition(
      ob::PlannerTerminationCondition([&] { return ++iterations > options.max_iterations; }),
      ob::timedPlannerTerminationCondition(options.time_limit_s));
  const ob::PlannerStatus status = setup.solve(stop);
  plan.iterations = iterations;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    plan.why = "no collision-free hand motion found in " + std::to_string(options.max_iterations) +
               " iterations (" + status.asString() + ")";
    return plan;
  }
  std::vector<Pose> path;
  for (const ob::State* state : setup.getSolutionPath().getStates()) path.push_back(PoseOf(state));
  // Shortened deterministically: from each kept pose, straight on to the farthest one in clear
  // view.
  plan.waypoints_WH.push_back(path.front());
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !MotionClear(path[i], path[j], load_H, obstacles_W, options)) --j;
    plan.waypoints_WH.push_back(path[j]);
    i = j;
  }
  plan.waypoints_WH.front() = start;
  plan.waypoints_WH.back() = goal;
  plan.solved = true;
  return plan;
}

}  // namespace ihm::strategies
