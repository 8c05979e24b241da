#pragma once
// MuJoCo (2.2.2, Debian's libmujoco-dev) for cross-check tests: a compiled
// model and its data. Only test_mujoco_*.cpp include this.
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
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

}  // namespace srw::testing
