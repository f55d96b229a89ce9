# Which DCP keeps a KTX-like trainset derailed at 300 km/h, and what load
# must it be designed for? The trainset of scenarios/ktx-like-300kmh-dcp1.yaml
# derailed by the stretched study device, onto a DCP of Type 1, 2 or 3 as in
# ktx-like-300kmh-dcp1/-dcp2/-dcp3.yaml, each with 20 random device
# positions within one sleeper spacing (0.65 m) around 142 m: 3 x 20 = 60
# cases of 2 s. docs/derailment.md "300 km/h" has the result.
name: ktx-300kmh-containment
base: ../ktx-like-300kmh-dcp1.yaml
set:
  cameras: "[]"                # no frames in a sweep
  expect: "null"               # the base's limits are for its own wall
parameters:
  containment:
    - "[{type: 1, offset: 0 m, width: 0.8 m, height: 0.20 m, start: 2 m, end: 445 m, load_cell_length: 5 m}]"
    - "[{type: 2, side: both, offset: 1.15 m, width: 0.15 m, height: 0.30 m, start: 2 m, end: 445 m, load_cell_length: 5 m}]"
    - "[{type: 3, side: both, offset: 1.2 m, width: 0.25 m, height: 0.45 m, start: 2 m, end: 445 m, load_cell_length: 5 m}]"
  derailment_device.position: {uniform: [141.675 m, 142.325 m]}
samples: 20
seed: 1
envelopes: [car_1.wheelset_1.y, car_2.wheelset_1.y]  # a "both" wall has a left and a right force column
