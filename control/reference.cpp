#include "control/reference.hpp"

namespace srw {

Reference Reference::setpoint(const VecX& theta_desired) {
  Reference reference;
  reference.setpoint_ = theta_desired;
  return reference;
}

Reference Reference::trajectory(const Model& model, JointTrajectory trajectory, const std::string& source) {
  Reference reference;
  reference.column_ = bindTrajectory(model, trajectory, source).column;
  reference.setpoint_ = VecX::Zero(3 + model.nj);
  reference.trajectory_ = std::make_shared<const JointTrajectory>(std::move(trajectory));
  return reference;
}

void Reference::evaluate(double t, TrackingReference& out, TrackingReference& scratch) const {
  const Eigen::Index n = setpoint_.size();
  out.position.resize(n);
  out.rate.resize(n);
  out.acceleration.resize(n);
  if (!trajectory_) {
    out.position = setpoint_;
    out.rate.setZero();
    out.acceleration.setZero();
    return;
  }
  trajectory_->evaluate(t, scratch.position, scratch.rate, scratch.acceleration);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int c = column_[i];
    out.position[i] = c < 0 ? 0.0 : scratch.position[c];
    out.rate[i] = c < 0 ? 0.0 : scratch.rate[c];
    out.acceleration[i] = c < 0 ? 0.0 : scratch.acceleration[c];
  }
}

}  // namespace srw
