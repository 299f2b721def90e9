// A program outside the idmpc tree: loads a URDF on a free-flyer and runs RNEA at rest.
#include <iostream>

#include <idmpc/rbd/configuration.hpp>
#include <idmpc/rbd/rnea.hpp>
#include <idmpc/rbd/urdf.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const idmpc::Model model = idmpc::loadUrdf(argv[1], {idmpc::RootJoint::FreeFlyer, {}});
  idmpc::Data data(model);
  const idmpc::VectorX q = idmpc::neutralConfiguration(model);
  const idmpc::VectorX zero = idmpc::VectorX::Zero(model.nv);
  const idmpc::VectorX& tau = idmpc::rnea(model, data, q, zero, zero);
  // At rest the free-flyer must carry the weight: tau_z = m g.
  const double expected = model.totalMass() * 9.81;
  std::cout << "nv=" << model.nv << " tau_z=" << tau[2] << " mg=" << expected << "\n";
  return std::abs(tau[2] - expected) < 1e-9 * expected ? 0 : 1;
}
