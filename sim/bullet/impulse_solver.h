#pragma once
// Bullet's sequential impulse solver with its iterations run here. Bullet 3.24 as Debian builds it
// solves each row through two calls and a function pointer (its SIMD rows are not compiled in),
// and a grasp's awake step is 30 iterations of 30-45 rows: over a third of a trial. One iteration
// here visits the rows in Bullet's order and solves each with the arithmetic of Bullet's scalar
// row solver, inline, so the impulses are the same bits; other solver modes go to Bullet.
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

namespace ihm::sim {

class ImpulseSolver final : public btSequentialImpulseConstraintSolver {
 public:
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds,
                                btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info,
                                btIDebugDraw* debug_drawer) override;
};

}  // namespace ihm::sim
