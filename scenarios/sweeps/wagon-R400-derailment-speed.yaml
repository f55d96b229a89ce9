# The speed at which the study's wagon leaves the 400 m curve with 160 mm
# of cant by itself (issue 17, must-hold 3), in 5 km/h steps between the
# last speed at which wagon-curve-overspeed.yaml keeps it on (210 km/h) and
# the first beyond it, with 8 s on a 600 m curve: time to settle into the
# curve and to climb out of it. No device, no DCP. A derailed case is
# `contained: no` with a lateral deviation of metres (events.csv says when
# and which wheel). Results in docs/alignment.md "Over-speed".
name: wagon-R400-derailment-speed
base: ../wagon-R400-curving.yaml
set:
  expect: "null"
  simulation.duration: "8 s"
  output.timeseries_rate: "100 Hz"
  track.alignment: "[{type: straight, length: 30 m}, {type: transition, length: 120 m}, {type: curve, length: 600 m, radius: 400 m, direction: left, cant: 160 mm}]"
parameters:
  vehicle.speed: {from: 200 km/h, to: 240 km/h, step: 5 km/h}
envelopes: [wheelset_1.offset, wheelset_1.left.vertical_force]
