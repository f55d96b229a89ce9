// Whether a cylinder and a box are certainly apart: the geometric test that
// core/src/collision_cull.cpp puts in front of Bullet's GJK (see there why).
// Bullet-free, so that it can be tested on its own.
#pragma once

#include <Eigen/Core>

namespace derail {

// In the cylinder's frame (axis along y, centre at the origin, half height
// h, radius r), a box centred at `centre` whose columns of `axes` are its
// three axes each scaled to its half extent. True only if the two are more
// than `gap` apart; false does not prove contact. Two necessary conditions
// of coming within `gap`: the box's extent along y reaches [-h, h] widened
// by `gap`, and its outline projected onto the x-z plane comes within
// r + gap of the origin.
bool cylinder_box_apart(double r, double h, const Eigen::Vector3d& centre,
                        const Eigen::Matrix3d& axes, double gap);

}  // namespace derail
