#include "planning/capture_start.hpp"

#include "core/kinematics.hpp"
#include "planning/inverse_kinematics.hpp"

namespace srw {

CaptureSetup captureSetup(const CaptureTarget& target) {
  CaptureSetup setup;
  setup.body.mass = target.mass;
  setup.body.p_TCm = target.p_TCm;
  setup.body.I_Cm_T = target.I_Cm_T;
  setup.start.R_IT = target.geometry.X_IT.linear();
  setup.start.p_ICm = target.geometry.X_IT * target.p_TCm;
  setup.start.v_ICm = target.v_ICm;
  setup.start.w_IT_T = setup.start.R_IT.transpose() * target.w_IT_I;
  for (const Handle& handle : target.handles) {
    Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();
    X_TG.linear() = handle.R_TG;
    X_TG.translation() = handle.p_TG;
    setup.welds.push_back({handle.arm, X_TG});
  }
  return setup;
}

ArmsAtHandles armsAtHandles(const Model& model, const CaptureTarget& target, const CaptureSetup& setup,
                            const FreeBodyState& at_capture, const VecX& q_robot) {
  ArmsAtHandles out;
  out.q_robot = q_robot;
  Data data(model);
  JointBounds bounds;
  bounds.lower = VecX::Constant(model.nj, -2.0 * M_PI);
  bounds.upper = VecX::Constant(model.nj, 2.0 * M_PI);
  for (std::size_t i = 0; i < target.handles.size(); ++i) {
    const Handle& handle = target.handles[i];
    const Eigen::Isometry3d X_IG = at_capture.framePose(setup.body) * setup.welds[i].X_TG;
    IkResult ik = solveArmIk(model, data, handle.arm, X_IG, out.q_robot, bounds);
    if (!ik.converged) {  // from the straight arm instead
      VecX straight = out.q_robot;
      const Arm& arm = model.arms[handle.arm];
      straight.segment(7 + arm.first_joint, arm.bodies.size()).setZero();
      ik = solveArmIk(model, data, handle.arm, X_IG, straight, bounds);
    }
    if (!ik.converged) {
      out.reached = false;
      out.failed_arm = handle.arm_name;
      out.position_error = ik.position_error;
      out.angle_error = ik.angle_error;
      return out;
    }
    out.q_robot.segment(7, model.nj) = ik.joints;
  }
  return out;
}

}  // namespace srw
