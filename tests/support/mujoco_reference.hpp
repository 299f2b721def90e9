#pragma once

// MuJoCo as an independent reference for idmpc's dynamics. The same robot is loaded into
// MuJoCo from an MJCF written separately from the URDF; joints are matched by name, the
// free-flyer by type. States are mapped between the two layouts:
//   idmpc free-flyer: q = [p, quat xyzw], v = [R^T pdot, omega_local]
//   MuJoCo free joint: qpos = [p, quat wxyz], qvel = [pdot (world), omega_local]
// so qvel = P v with P = blockdiag(R, I, permutation), and qacc = P a + [R (omega x v_lin); 0].

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/spatial/motion.hpp"

namespace idmpc::test {

/// An MJCF of the paper's chain written from the chain's specification (not from a Model).
std::string chainMjcf(int n);

/// The MJCF file that describes the model named `name` (see allModelNames()), or for chains
/// the text from chainMjcf with is_text = true.
struct MjcfSource {
  std::string path_or_text;
  bool is_text = false;
};
MjcfSource mjcfFor(const std::string& model_name);

class MujocoReference {
 public:
  MujocoReference(const Model& model, const MjcfSource& source);
  ~MujocoReference();
  MujocoReference(const MujocoReference&) = delete;
  MujocoReference& operator=(const MujocoReference&) = delete;

  /// idmpc (q, v) -> MuJoCo (qpos, qvel), written into data(); and back.
  void toMujoco(const VectorX& q, const VectorX& v);
  void fromMujoco(VectorX& q, VectorX& v) const;
  /// qvel = P v at the current qpos.
  MatrixX velocityMap() const;

  /// tau of mj_inverse at (q, v, a), in idmpc's layout.
  VectorX inverseDynamics(const VectorX& q, const VectorX& v, const VectorX& a);
  /// M from mj_fullM, in idmpc's layout.
  MatrixX massMatrix(const VectorX& q);
  /// qfrc_bias (C v + g) in idmpc's layout.
  VectorX bias(const VectorX& q, const VectorX& v);
  /// ddq from mj_forward with the generalized force tau, in idmpc's layout.
  VectorX forwardDynamics(const VectorX& q, const VectorX& v, const VectorX& tau);
  /// sum_k J_k^T f_k of frame forces, by mj_applyFT, in idmpc's layout (frame by name).
  VectorX frameForcesGeneralized(const Model& model,
                                 const VectorX& q,
                                 const std::vector<FrameForce>& forces,
                                 const VectorX& f);

  /// Whether MuJoCo has a body or site called name.
  bool hasObject(const std::string& name) const;
  /// toMujoco then mj_forward: positions, velocities and Jacobians below refer to this state.
  void update(const VectorX& q, const VectorX& v);
  /// World position, rotation, and world-aligned velocity of a body or site (after update).
  Vec3 position(const std::string& name);
  Mat3 rotation(const std::string& name);
  Motion velocityWorldAligned(const std::string& name);
  /// Jacobian (linear; angular) of the point of the body or site, world axes, idmpc layout.
  Matrix6X jacobianWorldAligned(const std::string& name);

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }

 private:
  int objectId(const std::string& name, int* type) const;

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int nq_ = 0, nv_ = 0;
  // For each idmpc body: MuJoCo joint id; qpos/dof addresses.
  struct JointMap {
    int idx_q, idx_v, nv;
    int mj_qpos, mj_dof;
    bool free;
  };
  std::vector<JointMap> map_;
};

}  // namespace idmpc::test
