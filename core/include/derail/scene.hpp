// A plain description of what there is to see: every object of the world
// as primitive parts (or the name of a mesh asset standing for it), and its
// pose. The renderer and the pose log read this; neither sees Bullet.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace derail {

struct ScenePart {
  enum class Kind { Box, CylinderY };  // cylinder axis along the object's local y
  Kind kind = Kind::Box;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box; cylinder: (radius, half length, radius)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();        // in the object's frame [m]
};

struct ScenePose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// The pose of dynamic object `object` (an index into
// SceneDescription::dynamic_objects).
struct IndexedPose {
  int object = 0;
  ScenePose pose;
};

struct SceneObject {
  std::string name;      // "wheelset_1", "sleeper_12", "rail_left.head"
  std::string category;  // slab, sleeper, rail, fastener, barrier, body, frame, wheelset (+ later: dcp, device)
  std::string mesh;      // mesh asset that may stand for the parts ("wheelset", "wagon_body"); empty: parts only
  bool dynamic = false;  // its pose can change during the run (it is in the pose log)
  ScenePose pose;        // at t = 0
  std::vector<ScenePart> parts;
  std::array<float, 3> colour{0.6f, 0.6f, 0.6f};  // linear RGB
};

struct SceneDescription {
  std::vector<SceneObject> objects;
  // Indices into `objects` of the dynamic ones, in pose-log order.
  std::vector<int> dynamic_objects;
};

}  // namespace derail
