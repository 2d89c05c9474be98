// Timing the moves that carry a product so that the grasp can hold it (ours). A product held
// above its centre of mass swings on the pads when the hand accelerates: the moment about the
// closing axis is the pads' torsion, and a soft pad that spends its limit surface on torsion has
// nothing left for the tangential load, so the product slides down the pads (bench task seed 9011:
// E, taken 72 mm above its centre of mass, slid 8.6 mm and was lost during a carry at the arm's
// full speed, with both pads at the gripper's 40 N). The joint limits alone do not know this; so
// each carrying trajectory is timed with the product's accelerations bounded, as fast as the
// bounds and the joint limits allow, the bounds the loosest for which the least normal force that
// holds the product's weight and inertia at every moment is within a share of the gripper's force.
#pragma once

#include "core/catalog/product_catalog.h"
#include "core/control/grasp_force_controller.h"
#include "core/control/held_load.h"
#include "core/control/limit_surface.h"
#include "core/kinematics/serial_chain.h"
#include "core/planning/path_parameterization.h"
#include "core/planning/quintic_interpolation.h"
#include "core/planning/task_planner.h"

namespace restock {

/// The load of `product` as `plan` holds it: its mass and friction, the centre of its bounding box
/// (where the plan's carried box sits) as the centre of mass, a uniform box's inertia, and the
/// grasp's width. Errors (kInvalidArgument): no mass, or a plan without a grasp width.
Expected<HeldLoad> HeldLoadOf(const ProductSpec& product, const TaskPlan& plan);
/// The same from the carried box (in the TCP frame) and the grasp's width.
Expected<HeldLoad> HeldLoadOf(const ProductSpec& product, const CollisionShape& carried, double grasp_width_m);

/// How hard the carry may ask the grasp.
struct CarryTimingConfig {
  double max_normal_force_n = 40;    // the gripper's force
  double usable_fraction = 0.6;      // the share of it the weight and inertia may need (ours: the
                                     // rest is the slipping controller's margin for what the
                                     // pads measure late or the plan does not know)
  double max_slowdown = 3;           // never slower than this (ours)
  double sample_period_s = 0.01;     // the demand is checked this often along the trajectory (ours)
};

/// The least normal force per pad that holds `load` throughout `trajectory` of frame `tcp_frame`
/// of `chain`, were it slowed uniformly by `slowdown` (>= 1): the hand's wrench on the product
/// (Newton-Euler from the frame's motion, by central differences) split between the two pads, the
/// moment about the closing axis as each pad's torsion, the moments about the other two axes as
/// opposite tangential forces `grasp_width_m` apart, each pad's need from the limit surface.
/// Preconditions (checked, throws RestockError): slowdown >= 1, a positive mass and grasp width.
double CarryNormalForceNeed(const SerialChain& chain, int tcp_frame, const QuinticTrajectory& trajectory,
                            const HeldLoad& load, const LimitSurface& ls, double slowdown);

/// Bounds on the held product's motion along `grid`'s path, as PathConstraints: each base-frame
/// component of its centre of mass's acceleration within +-max_linear_m_s2 and of the hand's
/// angular acceleration within +-max_angular_rad_s2 (the centripetal terms included: both are
/// linear in s'' and s'^2). The frame's motion is precomputed here, once per grid.
PathConstraintFn HeldAccelerationBounds(const SerialChain& chain, int tcp_frame, const PathGrid& grid,
                                        const HeldLoad& load, double max_linear_m_s2, double max_angular_rad_s2);

/// A carry along `geometry`'s path as fast as the joint limits allow while the grasp holds
/// (CarryNormalForceNeed within usable_fraction * max_normal_force_n): timed time-optimally
/// (path_parameterization.h), then, if that asks too much, the faster of two that hold: the
/// least uniform slowdown of it, and a timing with the product's accelerations bounded (which
/// keeps the speed where only the acceleration asks too much), the bounds the loosest that hold
/// by bisection (on their logarithm, 6 steps) between what the unbounded timing reaches and that
/// over max_slowdown^2. Where the weight alone needs more than the share (the grasp is then near
/// its limit, and every bit of inertia counts), or nothing holds, the time-optimal timing slowed
/// by max_slowdown. Preconditions (checked, throws RestockError): a positive mass and grasp
/// width, max_slowdown >= 1. Errors come from the timing.
Expected<QuinticTrajectory> TimeCarry(const SerialChain& chain, int tcp_frame, const QuinticTrajectory& geometry,
                                      const MotionLimits& limits, const HeldLoad& load, const LimitSurface& ls,
                                      const CarryTimingConfig& config = {});

}  // namespace restock
