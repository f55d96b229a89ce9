// core/vehicle_outline: the vehicle's solid parts as simple shapes, from its
// spec alone (no Bullet). The world builds its collision shapes and drawing
// parts from these; validation checks with them that containment walls
// stay clear of the running vehicle.
#pragma once

#include <string>
#include <vector>

#include "derail/scenario.hpp"
#include "derail/scene.hpp"

namespace derail {

// Wheel geometry for collision and drawing (not for on-rail contact, which
// uses the measured profile): 135 mm from the flange back to the outer face
// (S1002 rims), the flange 25 mm wide and 28 mm high.
inline constexpr double kWheelWidth = 0.135;
inline constexpr double kFlangeWidth = 0.025;
inline constexpr double kFlangeHeight = 0.028;
// Axle and axle boxes as one cylinder reaching this far past the boxes'
// centres (assumption: 0.1 m, a box's half width).
inline constexpr double kAxleRadius = 0.085;
inline constexpr double kAxleOverhang = 0.1;
// Bogie frame as an H (assumption): side frames this wide, transom this long.
inline constexpr double kSideFrameWidth = 0.25;
inline constexpr double kTransomLength = 0.4;

// Axle, treads and flanges as cylinders along the axle (y), in wheelset axes.
std::vector<ScenePart> wheelset_parts(const WheelsetSpec& ws);

// A bogie frame as two side frames over the axle boxes and a transom between
// them, each of the frame's height, in frame axes. Not one envelope box: that
// would reach down between and past the wheels and meet DCP walls and
// barriers that a real frame clears.
std::vector<ScenePart> bogie_frame_parts(const FrameSpec& fr, const WheelsetSpec& ws);

// One body of the detailed frame model (docs/model.md, "Detailed frame
// model"), at rest: its mass, principal inertia about its own centre of
// gravity, where that lies from the simplified frame's centre of gravity,
// and its solid parts (its share of bogie_frame_parts' H) in its own axes.
struct FrameBodyPart {
  std::string suffix;  // "" for the bolster, ".side_frame_left", ".side_frame_right"
  double mass = 0;
  Inertia inertia;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<ScenePart> parts;
};

// Bolster, left and right side frame. The side frames' inertias are those
// of uniform boxes (bogie.detailed side_frame_*); the bolster takes the
// rest of the mass and the rest of the inertia, so that the three together
// have the frame's mass, centre of gravity and inertia about it exactly.
// The bolster's inertia may come out negative or break the triangle
// inequality for implausible side frames: the loader rejects those.
std::vector<FrameBodyPart> detailed_frame_parts(const BogieSpec& bg, const WheelsetSpec& ws);

// y of the side frames' centre lines (the H outline's side frames).
double side_frame_offset(const FrameSpec& fr, const WheelsetSpec& ws);

// One solid part of the vehicle standing on straight track: it occupies
// y_min..y_max (track y) from z_bottom (above the rail top) upwards.
struct OutlinePart {
  std::string name;  // "wheel", "axle", "bogie frame", "car body"
  double y_min = 0, y_max = 0;
  double z_bottom = 0;
};

// The vehicle's running outline, at rest and centred on the track. A
// structure along the track inside it would be hit by the running vehicle.
std::vector<OutlinePart> running_outline(const VehicleSpec& v);

}  // namespace derail
