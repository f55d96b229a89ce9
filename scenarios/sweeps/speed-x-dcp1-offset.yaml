# The wagon derailed onto a DCP Type 1 (scenarios/wagon-52kmh-dcp1.yaml):
# speed x the wall's lateral offset from the track centre line, 5 x 5 = 25
# cases of the base's 2.5 s. The speeds carry the weights of an assumed
# traffic mix (for the weighted mean of envelope.csv). docs/sweeps.md: the
# format, the outputs and this sweep's throughput on 2 cores.
name: speed-x-dcp1-offset
base: ../wagon-52kmh-dcp1.yaml
parameters:
  vehicle.speed:
    values: [40 km/h, 45 km/h, 50 km/h, 55 km/h, 60 km/h]
    weights: [0.1, 0.2, 0.4, 0.2, 0.1]   # assumption: a traffic mix
  containment[0].offset: {from: -100 mm, to: 100 mm, step: 50 mm}
envelopes: [wheelset_1.y, wheelset_2.y, dcp_1.force]
