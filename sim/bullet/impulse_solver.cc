#include "sim/bullet/impulse_solver.h"

#include <type_traits>

namespace ihm::sim {
namespace {

// u . v as btVector3::dot adds it up: (x + y) + z.
inline btScalar Dot(const btVector3& u, const btVector3& v) {
  return u.x() * v.x() + u.y() * v.y() + u.z() * v.z();
}

// One row of the projected Gauss-Seidel iteration: the impulse change that cancels the row's
// velocity error, the accumulated impulse clamped to the row's limits (the upper one unless
// kLowerOnly), applied to both bodies. Returns the change in velocity units, as Bullet's does.
template <bool kLowerOnly>
inline btScalar SolveRow(btSolverBody& a, btSolverBody& b, const btSolverConstraint& c) {
  btScalar delta = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  const btScalar velocity_a = Dot(c.m_contactNormal1, a.internalGetDeltaLinearVelocity()) +
                              Dot(c.m_relpos1CrossNormal, a.internalGetDeltaAngularVelocity());
  const btScalar velocity_b = Dot(c.m_contactNormal2, b.internalGetDeltaLinearVelocity()) +
                              Dot(c.m_relpos2CrossNormal, b.internalGetDeltaAngularVelocity());
  delta -= velocity_a * c.m_jacDiagABInv;
  delta -= velocity_b * c.m_jacDiagABInv;
  const btScalar sum = btScalar(c.m_appliedImpulse) + delta;
  if (sum < c.m_lowerLimit) {
    delta = c.m_lowerLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_lowerLimit;
  } else if (!kLowerOnly && sum > c.m_upperLimit) {
    delta = c.m_upperLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_upperLimit;
  } else {
    c.m_appliedImpulse = sum;
  }
  a.internalApplyImpulse(c.m_contactNormal1 * a.internalGetInvMass(), c.m_angularComponentA, delta);
  b.internalApplyImpulse(c.m_contactNormal2 * b.internalGetInvMass(), c.m_angularComponentB, delta);
  return delta * (1. / c.m_jacDiagABInv);
}

}  // namespace

btScalar ImpulseSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                             int num_bodies, btPersistentManifold** manifolds,
                                             int num_manifolds, btTypedConstraint** constraints,
                                             int num_constraints, const btContactSolverInfo& info,
                                             btIDebugDraw* debug_drawer) {
  if ((info.m_solverMode &
       (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS)) != 0) {
    return btSequentialImpulseConstraintSolver::solveSingleIteration(
        iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
        debug_drawer);
  }
  const auto bodies_of_rows = [&] {
    return m_tmpSolverBodyPool.size() > 0 ? &m_tmpSolverBodyPool[0] : nullptr;
  };
  btSolverBody* solver_bodies = bodies_of_rows();
  btScalar residual2 = 0;
  const auto solve = [&](const btSolverConstraint& row, auto lower_only) {
    const btScalar residual = SolveRow<decltype(lower_only)::value>(
        solver_bodies[row.m_solverBodyIdA], solver_bodies[row.m_solverBodyIdB], row);
    residual2 = btMax(residual2, residual * residual);
  };
  using Generic = std::false_type;
  using LowerOnly = std::true_type;

  // The joints' rows, each for as many iterations as its constraint asks.
  for (int j = 0; j < m_tmpSolverNonContactConstraintPool.size(); ++j) {
    const btSolverConstraint& row =
        m_tmpSolverNonContactConstraintPool[m_orderNonContactConstraintPool[j]];
    if (iteration < row.m_overrideNumSolverIterations) solve(row, Generic{});
  }
  if (iteration >= info.m_numIterations) return residual2;
  for (int j = 0; j < num_constraints;
       ++j) {  // constraints that solve themselves (none of Bullet's own do now)
    if (!constraints[j]->isEnabled()) continue;
    const int a = getOrInitSolverBody(constraints[j]->getRigidBodyA(), info.m_timeStep);
    const int b = getOrInitSolverBody(constraints[j]->getRigidBodyB(), info.m_timeStep);
    constraints[j]->solveConstraintObsolete(m_tmpSolverBodyPool[a], m_tmpSolverBodyPool[b],
                                            info.m_timeStep);
  }
  solver_bodies = bodies_of_rows();  // the calls above may have added solver bodies
  // The contacts' normal rows, then their friction rows within the friction cone of the normal
  // impulse, then their spinning (and rolling) rows within theirs, capped at the friction itself.
  for (int j = 0; j < m_tmpSolverContactConstraintPool.size(); ++j)
    solve(m_tmpSolverContactConstraintPool[m_orderTmpConstraintPool[j]], LowerOnly{});
  for (int j = 0; j < m_tmpSolverContactFrictionConstraintPool.size(); ++j) {
    btSolverConstraint& row =
        m_tmpSolverContactFrictionConstraintPool[m_orderFrictionConstraintPool[j]];
    const btScalar normal_impulse =
        m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (normal_impulse > btScalar(0)) {
      row.m_lowerLimit = -(row.m_friction * normal_impulse);
      row.m_upperLimit = row.m_friction * normal_impulse;
      solve(row, Generic{});
    }
  }
  for (int j = 0; j < m_tmpSolverContactRollingFrictionConstraintPool.size(); ++j) {
    btSolverConstraint& row = m_tmpSolverContactRollingFrictionConstraintPool[j];
    const btScalar normal_impulse =
        m_tmpSolverContactConstraintPool[row.m_frictionIndex].m_appliedImpulse;
    if (normal_impulse > btScalar(0)) {
      btScalar limit = row.m_friction * normal_impulse;
      if (limit > row.m_friction) limit = row.m_friction;
      row.m_lowerLimit = -limit;
      row.m_upperLimit = limit;
      solve(row, Generic{});
    }
  }
  return residual2;
}

}  // namespace ihm::sim
