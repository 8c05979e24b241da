#pragma once
// MuJoCo (2.2.2, Debian's libmujoco-dev) for cross-check tests: a compiled
// model and its data, and the entry-by-entry error measures the cross-checks
// compare with (derived in tests/core/test_mujoco_crosscheck.cpp). Only
// test_mujoco_*.cpp include this: MuJoCo is a cross-check dependency.
#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/model.hpp"

namespace srw::testing {

// A compiled MuJoCo model and its data, loaded from an XML string through
// MuJoCo's virtual file system (no temporary file to clean up).
class MujocoRobot {
 public:
  explicit MujocoRobot(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    const char* file_name = "robot.xml";
    char error[1000] = "";
    if (mj_makeEmptyFileVFS(vfs.get(), file_name, static_cast<int>(xml.size())) == 0) {
      const int index = mj_findFileVFS(vfs.get(), file_name);
      std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
      model_ = mj_loadXML(file_name, vfs.get(), error, sizeof(error));
    } else {
      std::snprintf(error, sizeof(error), "cannot create the file in MuJoCo's VFS");
    }
    mj_deleteVFS(vfs.get());
    if (!model_) throw std::runtime_error(std::string("mj_loadXML: ") + error);
    data_ = mj_makeData(model_);
  }
  ~MujocoRobot() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  /// Body k's central inertia as compiled, in body axes (k + 1: MuJoCo's
  /// body 0 is the world).
  Mat3 compiledInertia(int k) const {
    const int id = k + 1;
    const mjtNum* q = model_->body_iquat + 4 * id;
    const Mat3 R_LP = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    const Vec3 principal(model_->body_inertia[3 * id], model_->body_inertia[3 * id + 1],
                         model_->body_inertia[3 * id + 2]);
    return R_LP * principal.asDiagonal() * R_LP.transpose();
  }

  /// Loads a model file (MJCF or URDF) from disk, resolving meshes next to it.
  static std::unique_ptr<MujocoRobot> fromFile(const std::string& path) {
    char error[1000] = "";
    mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (!model) throw std::runtime_error("mj_loadXML(" + path + "): " + error);
    return std::unique_ptr<MujocoRobot>(new MujocoRobot(model));
  }

  /// No joint-limit constraint forces (the dynamics without constraints).
  void disableJointLimits() { model_->opt.disableflags |= mjDSBL_LIMIT; }
  /// Mutable access, e.g. to set the gravity of a loaded URDF to zero.
  mjModel* mutableModel() { return model_; }

  const mjModel* m() const { return model_; }
  mjData* d() const { return data_; }

  /// Sets qpos, qvel and the applied generalised force, with no actuation.
  void setState(const VecX& q, const VecX& u, const VecX& Q) const {
    Eigen::Map<VecX>(data_->qpos, model_->nq) = q;
    Eigen::Map<VecX>(data_->qvel, model_->nv) = u;
    Eigen::Map<VecX>(data_->qfrc_applied, model_->nv) = Q;
    for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = 0.0;
  }

  MatX massMatrix() const {
    // mj_fullM writes a row-major nv x nv array; M is symmetric anyway.
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(model_->nv, model_->nv);
    mj_fullM(model_, M.data(), data_->qM);
    return M;
  }
  VecX vector(const mjtNum* values) const { return Eigen::Map<const VecX>(values, model_->nv); }

  int id(mjtObj type, const std::string& name) const {
    const int id = mj_name2id(model_, type, name.c_str());
    if (id < 0) throw std::runtime_error("MuJoCo model has no object named " + name);
    return id;
  }

 private:
  explicit MujocoRobot(mjModel* model) : model_(model), data_(mj_makeData(model)) {}
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

inline Vec3 position(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }
inline Mat3 rotation(const mjtNum* row_major) {
  Mat3 R;
  R << row_major[0], row_major[1], row_major[2], row_major[3], row_major[4], row_major[5], row_major[6],
      row_major[7], row_major[8];
  return R;
}

inline double relative(const MatX& ours, const MatX& theirs) { return (ours - theirs).norm() / theirs.norm(); }

// max_ij |dM_ij| / sqrt(M_ii M_jj)
inline double worstScaledMatrixError(const MatX& ours, const MatX& theirs) {
  double worst = 0.0;
  for (int i = 0; i < theirs.rows(); ++i)
    for (int j = 0; j < theirs.cols(); ++j)
      worst = std::max(worst, std::abs(ours(i, j) - theirs(i, j)) / std::sqrt(theirs(i, i) * theirs(j, j)));
  return worst;
}

// max_i |dQ_i| / (sqrt(M_ii) |Q|_{M^-1}) for a generalised force Q.
inline double worstScaledForceError(const VecX& ours, const VecX& theirs, const MatX& M) {
  const double norm = std::sqrt(theirs.dot(M.llt().solve(theirs)));
  double worst = 0.0;
  for (int i = 0; i < theirs.size(); ++i)
    worst = std::max(worst, std::abs(ours[i] - theirs[i]) / (std::sqrt(M(i, i)) * norm));
  return worst;
}

// max_i |da_i| / (sqrt((M^-1)_ii) |a|_M) for an acceleration a.
inline double worstScaledAccelerationError(const VecX& ours, const VecX& theirs, const MatX& M) {
  const MatX M_inverse = M.llt().solve(MatX::Identity(M.rows(), M.cols()));
  const double norm = std::sqrt(theirs.dot(M * theirs));
  double worst = 0.0;
  for (int i = 0; i < theirs.size(); ++i)
    worst = std::max(worst, std::abs(ours[i] - theirs[i]) / (std::sqrt(M_inverse(i, i)) * norm));
  return worst;
}

}  // namespace srw::testing
