# A tiny sweep for the tests: the lone bogie on straight track, 0.1 s, 2 x 2 cases.
name: tiny
base: ../../../scenarios/bogie-27kmh-straight.yaml
set:
  simulation.duration: 0.1 s
parameters:
  vehicle.speed:
    values: [20 km/h, 27 km/h]
    weights: [0.25, 0.75]
  track.friction: {from: 0.25, to: 0.35, step: 0.1}
envelopes: [wheelset_1.y, wheelset_2.y]
