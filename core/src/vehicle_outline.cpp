#include "derail/vehicle_outline.hpp"

#include <algorithm>

namespace derail {
namespace {

using Vec3 = Eigen::Vector3d;

ScenePart box(const Vec3& half, const Vec3& offset = Vec3::Zero()) {
  return {ScenePart::Kind::Box, half, offset};
}
ScenePart cylinder(double radius, double half_length, const Vec3& offset) {
  return {ScenePart::Kind::CylinderY, Vec3(radius, half_length, radius), offset};
}

double side_frame_y(const FrameSpec& fr, const WheelsetSpec& ws) { return side_frame_offset(fr, ws); }

}  // namespace

// Over the axle boxes, inside the frame's width.
double side_frame_offset(const FrameSpec& fr, const WheelsetSpec& ws) {
  return std::min(ws.axle_box_spacing / 2, fr.width / 2 - std::min(kSideFrameWidth, fr.width / 4) / 2);
}

std::vector<FrameBodyPart> detailed_frame_parts(const BogieSpec& bg, const WheelsetSpec& ws) {
  const FrameSpec& fr = bg.frame;
  const DetailedFrameSpec& d = bg.detailed;
  const std::vector<ScenePart> h = bogie_frame_parts(fr, ws);  // left, right side frame, transom
  const double y = side_frame_offset(fr, ws);
  // A side frame as a uniform box; all three centres of gravity at the
  // frame's height and x, the side frames symmetric: the frame's CG holds.
  const double m = d.side_frame_mass, a = d.side_frame_length, b = 2 * h[0].half_extents.y(),
               c = d.side_frame_height;
  const Inertia side{m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12};
  // Parallel axis: the side frames sit y off the CG, so they add m y^2 to roll and yaw.
  const Inertia bolster{fr.inertia.ixx - 2 * (side.ixx + m * y * y), fr.inertia.iyy - 2 * side.iyy,
                        fr.inertia.izz - 2 * (side.izz + m * y * y)};
  std::vector<FrameBodyPart> out;
  out.push_back({"", fr.mass - 2 * m, bolster, Vec3::Zero(), {h[2]}});
  for (int i = 0; i < 2; ++i) {
    ScenePart p = h[size_t(i)];
    p.offset = Vec3::Zero();
    out.push_back({i == 0 ? ".side_frame_left" : ".side_frame_right", m, side, h[size_t(i)].offset, {p}});
  }
  return out;
}

std::vector<ScenePart> wheelset_parts(const WheelsetSpec& ws) {
  std::vector<ScenePart> parts = {cylinder(kAxleRadius, ws.axle_box_spacing / 2 + kAxleOverhang, Vec3::Zero())};
  for (double side : {1.0, -1.0}) {
    parts.push_back(cylinder(ws.wheel_radius, kWheelWidth / 2,
                             Vec3(0, side * (ws.back_to_back / 2 + kWheelWidth / 2), 0)));
    parts.push_back(cylinder(ws.wheel_radius + kFlangeHeight, kFlangeWidth / 2,
                             Vec3(0, side * (ws.back_to_back / 2 + kFlangeWidth / 2), 0)));
  }
  return parts;
}

std::vector<ScenePart> bogie_frame_parts(const FrameSpec& fr, const WheelsetSpec& ws) {
  const double side_width = std::min(kSideFrameWidth, fr.width / 4);
  const double side_y = side_frame_y(fr, ws);
  const double transom_length = std::min(kTransomLength, fr.length / 2);
  std::vector<ScenePart> parts;
  for (double side : {1.0, -1.0})
    parts.push_back(box(Vec3(fr.length, side_width, fr.height) / 2, Vec3(0, side * side_y, 0)));
  parts.push_back(box(Vec3(transom_length, 2 * side_y - side_width, fr.height) / 2));
  return parts;
}

std::vector<OutlinePart> running_outline(const VehicleSpec& v) {
  const WheelsetSpec& ws = v.wheelset;
  const FrameSpec& fr = v.bogie.frame;
  std::vector<OutlinePart> out;
  const double wheel_in = ws.back_to_back / 2, wheel_out = wheel_in + kWheelWidth;
  out.push_back({"left wheel", wheel_in, wheel_out, -kFlangeHeight});
  out.push_back({"right wheel", -wheel_out, -wheel_in, -kFlangeHeight});
  const double axle_end = ws.axle_box_spacing / 2 + kAxleOverhang;
  out.push_back({"axle and axle boxes", -axle_end, axle_end, ws.wheel_radius - kAxleRadius});
  const double frame_bottom = fr.cg_height - fr.height / 2;
  const double side_width = std::min(kSideFrameWidth, fr.width / 4);
  const double side_y = side_frame_y(fr, ws);
  out.push_back({"bogie frame (left side frame)", side_y - side_width / 2, side_y + side_width / 2, frame_bottom});
  out.push_back({"bogie frame (right side frame)", -side_y - side_width / 2, -side_y + side_width / 2, frame_bottom});
  out.push_back({"bogie frame (transom)", -side_y + side_width / 2, side_y - side_width / 2, frame_bottom});
  if (v.body) out.push_back({"car body", -v.body->width / 2, v.body->width / 2, v.body->cg_height - v.body->height / 2});
  return out;
}

}  // namespace derail
