# The wagon derailed onto a DCP Type 1 (scenarios/wagon-52kmh-dcp1.yaml):
# speed x the wall's lateral offset from the track centre line, 3 x 3 = 9
# cases of 1.5 s (the derailment is at ~0.24 s, the wall's peak load within
# the first second). docs/sweeps.md: the format, the outputs, the figures.
name: speed-x-dcp1-offset
base: ../wagon-52kmh-dcp1.yaml
set:
  simulation.duration: 1.5 s
parameters:
  vehicle.speed: [40 km/h, 52 km/h, 60 km/h]
  containment[0].offset: {from: -100 mm, to: 100 mm, step: 100 mm}
envelopes: [wheelset_1.y, wheelset_2.y, dcp_1.force]
