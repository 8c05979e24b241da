#include "core/model.hpp"

#include <cmath>

#include <stdexcept>

namespace srw {

void Model::finalize() {
  if (bodies.empty() || bodies[0].parent != -1)
    throw std::invalid_argument("Model::finalize: bodies[0] must be the base (parent -1)");
  nj = 0;
  joint_body.clear();
  total_mass = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    Body& body = bodies[k];
    total_mass += body.mass;
    body.R_PJ_is_identity = body.R_PJ.isIdentity(0.0);
    body.axis_coordinate = -1;
    for (int c = 0; c < 3; ++c)
      if (std::abs(body.axis_L[c]) == 1.0 && body.axis_L[(c + 1) % 3] == 0.0 && body.axis_L[(c + 2) % 3] == 0.0) {
        body.axis_coordinate = c;
        body.axis_sign = body.axis_L[c];
      }
    if (k == 0) continue;
    if (body.parent < 0 || body.parent >= static_cast<int>(k))
      throw std::invalid_argument("Model::finalize: body '" + body.name +
                                  "' must come after its parent");
    body.joint = nj++;
    joint_body.push_back(static_cast<int>(k));
  }
  nq = 7 + nj;
  nv = 6 + nj;
  dof_parent.assign(nv, -1);
  for (int i = 1; i < 6; ++i) dof_parent[i] = i - 1;
  for (int j = 0; j < nj; ++j) {
    const Body& body = bodies[joint_body[j]];
    dof_parent[6 + j] = body.parent == 0 ? 5 : 6 + bodies[body.parent].joint;
  }
  dof_chain_start.assign(nv, 0);
  for (int k = 6; k < nv; ++k) {
    if (dof_parent[k] != 5 && dof_parent[k] != k - 1)
      throw std::invalid_argument("Model::finalize: body '" + bodies[joint_body[k - 6]].name +
                                  "' branches its arm; arms must be serial chains");
    dof_chain_start[k] = dof_parent[k] == 5 ? k : dof_chain_start[k - 1];
  }
  int expected_first = 0;
  for (const Arm& arm : arms) {
    if (arm.bodies.empty())
      throw std::invalid_argument("Model::finalize: arm '" + arm.name + "' has no links");
    if (bodies[arm.bodies.front()].joint != arm.first_joint || arm.first_joint != expected_first)
      throw std::invalid_argument("Model::finalize: arm '" + arm.name +
                                  "' joints are not numbered arm-major");
    expected_first += static_cast<int>(arm.bodies.size());
  }
}

int Model::bodyIndex(const std::string& body_name) const {
  for (std::size_t k = 0; k < bodies.size(); ++k)
    if (bodies[k].name == body_name) return static_cast<int>(k);
  return -1;
}

Data::Data(const Model& model)
    : R_IL(model.bodies.size(), Mat3::Identity()),
      p_IL(model.bodies.size(), Vec3::Zero()),
      p_ICm(model.bodies.size(), Vec3::Zero()),
      axis_I(model.bodies.size(), Vec3::Zero()),
      S(Matrix6X::Zero(6, model.nv)),
      inertia(model.bodies.size()),
      composite(model.bodies.size()),
      V(model.bodies.size(), Vec6::Zero()),
      A(model.bodies.size(), Vec6::Zero()),
      f(model.bodies.size(), Vec6::Zero()),
      M(MatX::Zero(model.nv, model.nv)),
      Q_N(VecX::Zero(model.nv)),
      tau(VecX::Zero(model.nv)),
      U(MatX::Zero(model.nv, model.nv)),
      D_inverse(VecX::Zero(model.nv)),
      u_dot(VecX::Zero(model.nv)) {}

}  // namespace srw
