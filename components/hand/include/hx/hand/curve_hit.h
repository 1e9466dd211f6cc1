// Where one finger's lookup curve first meets the world. The one C++ form of
// a curve hit: the scene's curve query (components/scene) fills it, the
// lookup's inverse mapping (components/lookup) reads it; on DDS it travels
// as hx::CurveHit (idl/hx/scene.idl), with the material's stiffness and the
// god-object proxy beside it.
#pragma once

#include <Eigen/Core>

#include <array>

#include "hx/hand/hand_model.h"

namespace hx::hand {

struct CurveHit {
  bool hit = false;
  int segment = -1;       ///< first segment (curve order) that meets the world; i joins vertices i and i + 1
  double fraction = 0.0;  ///< in [0, 1] along that segment (the nearest hit in it)
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  /// Unit geometric normal of the hit surface, turned to face the segment's start.
  Eigen::Vector3d normal_world = Eigen::Vector3d::Zero();
  int material_id = -1;
  int collider_id = -1;     ///< the scene's collider (-1: none or not known)
  int triangle_index = -1;  ///< within the collider (-1: not a mesh)
  int object_index = -1;    ///< a movable object of hx_world hit (hx/world/objects' index; -1: the static scene)
};

using CurveHits = std::array<CurveHit, kFingerCount>;

}  // namespace hx::hand
