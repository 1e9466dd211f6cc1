#include "hx/cable_gateway/string_wrench.h"

#include "hx/tension/structure_matrix.h"

namespace hx::cable_gateway {

StringWrench string_wrench(const tension::Geometry& geometry, const tension::EffectorPose& pose,
                           const tension::StringArray& tensions_n) {
  // K t with hx_tension's 7x8 structure matrix (force, moment about P, grasp).
  const tension::StructureMatrix7 structure = tension::structure_matrix_with_grasp(geometry, pose);
  const tension::Wrench7 w = structure * Eigen::Map<const tension::Tensions>(tensions_n.data());
  StringWrench wrench;
  wrench.force_n = w.head<3>();
  wrench.moment_nm = w.segment<3>(3);
  wrench.grasp_force_n = w[6];
  return wrench;
}

}  // namespace hx::cable_gateway
