#pragma once

// MuJoCo as the closed-loop plant: an engine no part of idmpc wrote, with contacts. The
// robot is loaded from an MJCF whose joints carry the names of the idmpc model's joints (a
// free joint for a free-flyer root): a user's file, or a text such as the one generateMjcf
// writes from the model alone (sim/mjcf_generator.hpp). States are read and written in
// idmpc's layout:
//   idmpc free-flyer: q = [p, quat xyzw], v = [R^T pdot, omega_local]
//   MuJoCo free joint: qpos = [p, quat wxyz], qvel = [pdot (world), omega_local].
// Torques on the actuated joints are applied as generalized forces (qfrc_applied), held
// constant over each control period (zero-order hold), with simulation steps of the MJCF's
// timestep or less.
//
// Perturbations the controller's model does not know: external wrenches on a body for a time
// window (a push), and body mass changes (a payload). MuJoCo's instability warnings (it resets
// the state itself when accelerations blow up) are caught after every step: failure() says
// which, and the state is no longer trusted.

#include <memory>
#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"
#include "idmpc/sim/plant.hpp"

struct mjModel_;
struct mjData_;

namespace idmpc {

class MujocoSim final : public Plant {
 public:
  /// Throws idmpc::Error if the file cannot be loaded, sizes disagree or a joint is missing.
  /// timestep > 0 overrides the MJCF's.
  MujocoSim(const Model& model, const std::string& mjcf_path, double timestep = 0.0);
  /// The same from the text of an MJCF, e.g. generateMjcf(model, options), loaded from memory
  /// as a file of MuJoCo's VFS: nothing is written to disk. A file the text refers to, such as
  /// a mesh, is read from disk relative to the working directory.
  static std::unique_ptr<MujocoSim> fromMjcfText(const Model& model,
                                                 const std::string& xml,
                                                 double timestep = 0.0);
  ~MujocoSim();
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  /// Sets the state (idmpc layout) and zeroes the time.
  void reset(const VectorX& q, const VectorX& v) override;
  /// Advances by dt under the generalized torque tau (nv; passive entries are ignored).
  void step(const VectorX& tau, double dt) override;

  /// The state in idmpc's layout, as of the last reset, step or forward.
  const VectorX& q() const override { return q_; }
  const VectorX& v() const override { return v_; }
  void state(VectorX& q, VectorX& v) const;
  double time() const override;
  double timestep() const;

  /// idmpc (q, v) <-> MuJoCo (qpos, qvel), on this simulator's data.
  void toMujoco(const VectorX& q, const VectorX& v);
  void fromMujoco(VectorX& q, VectorX& v) const;

  /// Adds a wrench window (see ExternalWrench). Throws idmpc::Error for an unknown body, a
  /// non-finite entry or t_end < t_begin.
  void addExternalWrench(const ExternalWrench& wrench);
  void clearExternalWrenches();
  /// Multiplies the mass and rotational inertia of a MuJoCo body by scale > 0 (the centre of
  /// mass stays), e.g. 1.2 for a base 20 % heavier than the controller's model.
  void scaleBodyMass(const std::string& body, double scale);
  /// Adds a point mass (kg, >= 0) at `position` in the MuJoCo body's frame (a payload): the
  /// body's mass, centre of mass and principal inertia are recomputed. Throws idmpc::Error for
  /// an unknown body or a negative or non-finite value.
  void addPayload(const std::string& body, double mass, const Vec3& position);
  double bodyMass(const std::string& body) const;
  /// Empty, or MuJoCo's warning that made the simulation untrustworthy (the first one).
  const std::string& failure() const override { return failure_; }

  /// World position of a MuJoCo site or body by name.
  Vec3 position(const std::string& name) const;
  /// Recomputes positions after a reset (mj_forward).
  void forward();
  /// The lowest point of the geoms that collide (contype != 0) other than the floor plane.
  double lowestCollisionPoint() const;

  mjModel_* mjModel() const { return m_; }
  mjData_* mjData() const { return d_; }

 private:
  struct JointMap {
    int idx_q, idx_v, nv, mj_qpos, mj_dof;
    bool free, passive;
  };
  /// Takes ownership of the loaded m; `source` names it in messages.
  MujocoSim(const Model& model, mjModel_* m, const std::string& source, double timestep);
  void mapJoints(const std::string& source);
  int bodyId(const std::string& body) const;
  void applyWrenches();
  void recomputeConstants();
  void checkWarnings(double t);
  struct Window {
    int body;
    ExternalWrench wrench;
  };

  const Model& model_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<JointMap> map_;
  VectorX q_, v_;
  std::vector<Window> wrenches_;
  std::string failure_;
};

}  // namespace idmpc
