# At what speed does the study's wagon leave a curve with 160 mm of cant,
# against the curve's radius? The wagon of scenarios/wagon-R400-curving.yaml,
# no device, no DCP, 5 s from the straight into a curve of 300, 400 or
# 600 m, at 130-270 km/h: 3 x 8 = 24 cases. A derailed case shows as a
# lateral deviation of tens of centimetres (events.csv says when); the
# rigid-vehicle overturning speed by formula is beside it in
# docs/alignment.md "Over-speed".
name: wagon-curve-overspeed
base: ../wagon-R400-curving.yaml
set:
  expect: "null"
  simulation.duration: "5 s"
  output.timeseries_rate: "100 Hz"
  track.alignment: "[{type: straight, length: 30 m}, {type: transition, length: 120 m}, {type: curve, length: 450 m, radius: 400 m, direction: left, cant: 160 mm}]"
parameters:
  track.alignment[2].radius: [300 m, 400 m, 600 m]
  vehicle.speed: [130 km/h, 150 km/h, 170 km/h, 190 km/h, 210 km/h, 230 km/h, 250 km/h, 270 km/h]
envelopes: [wheelset_1.offset, wheelset_1.left.vertical_force]
