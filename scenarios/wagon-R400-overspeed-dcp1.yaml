# The study's wagon (as in wagon-R400-curving.yaml) over-speeding into a
# 400 m curve with 160 mm of cant, with no derailment device, onto a DCP
# Type 1 between the rails. Issue 17's over-speed case; docs/alignment.md "Over-speed onto DCPs".
# The sweep scenarios/sweeps/wagon-R400-derailment-speed.yaml finds that the
# wagon stays on this curve up to 225 km/h and leaves it from 230 km/h
# (the rigid vehicle's overturning speed by formula: 253 km/h); at 235 km/h
# it leaves by itself some 80 m into the curve, outwards (to the right),
# its inner (left) wheels lifting first. One of two scenarios that differ
# only in `containment`: wagon-R400-overspeed-dcp1 and -dcp3.
#
# Values marked "study" come from the paper's tables; values marked
# "assumption" are not given by the study and were chosen as stated.
name: wagon-R400-overspeed-dcp1
description: Study wagon at 235 km/h in a 400 m curve with 160 mm cant, derailing by over-speed onto a DCP Type 1 (between the rails).

simulation:
  duration: 6 s                # the curve from 2 s on; it leaves its rails at about 3.2 s
  time_step: 0.0625 ms         # converged here, not at the 0.5 ms default: the car leans out on its
                               # outer wheels (and on a Type 3 wall), a marginal state; the Type 3
                               # outcome moves with the step down to 0.0625 ms (docs/alignment.md)

output:
  timeseries_rate: 200 Hz

track:
  alignment:                   # assumption (as wagon-R400-curving); track.length follows: 750 m
    - {type: straight, length: 30 m}
    - {type: transition, length: 120 m}
    - {type: curve, length: 600 m, radius: 400 m, direction: left, cant: 160 mm}
  gauge: 1435 mm               # study Table 6
  friction: 0.3                # study s. 2: wheel-rail friction coefficient
  rail:
    profile: ../assets/profiles/60E1_1in40.prr   # assumption: 60E1, inclined 1:40 (Rheda 2000)
  sleepers:
    spacing: 650 mm            # assumption: Rheda 2000 typical (600-650 mm)
  fasteners:
    distance_from_rail: 155 mm # study 4.1: tension clamp 155 mm from the rail

vehicle:
  name: study wagon
  speed: 235 km/h              # assumption: 5 km/h over the speed that derails it (sweep above)
  start_position: 20 m
  body:
    mass: 5.0 t                # study Table 7
    inertia: {ixx: 4166 kg*m^2, iyy: 58835 kg*m^2, izz: 62610 kg*m^2}  # study Table 7
    cg_height: 1.2 m           # assumption: underframe-type body
    bogie_centres: 8.0 m       # assumption: consistent with Iyy (radius of gyration 3.43 m)
    length: 12 m               # assumption (envelope)
    width: 2.8 m               # assumption (envelope)
    link:                      # study 4.4: centre pivot plus two side bearers per bogie
      pivot_height: 0.75 m             # assumption
      side_bearer_spacing: 1.7 m       # assumption
      side_bearer_stiffness: 5 kN/mm   # assumption: elastomer constant-contact bearer
      side_bearer_damping: 20 kN*s/m   # assumption
  bogie:
    kind: welded
    wheelbase: 1800 mm         # study Table 6
    frame:
      mass: 1961 kg            # study Table 6
      inertia: {ixx: 1563 kg*m^2, iyy: 1114 kg*m^2, izz: 2574 kg*m^2}  # study Table 6
      cg_height: 0.55 m        # assumption
      length: 3183 mm          # study Table 6
      width: 2256 mm           # study Table 6
    primary:                   # per axle box seat: outer + inner coil (study Table 8)
      coils:
        - {stiffness: 42.35 kgf/mm, free_length: 270 mm, solid_height: 155 mm}  # outer
        - {stiffness: 76.36 kgf/mm, free_length: 228 mm, solid_height: 138 mm}  # inner
      solid_stiffness: 200 kN/mm       # assumption: coil block contact
      vertical_damping: 10 kN*s/m      # assumption (damping ratio ~0.2 on the outer coil)
      longitudinal_stiffness: 5 kN/mm  # assumption: axle box guidance
      lateral_stiffness: 2 kN/mm       # assumption
  wheelset:
    mass: 1269.5 kg            # (bogie 4500 kg - frame 1961 kg) / 2: wheelset, axle boxes, springs
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}  # assumption: typical freight wheelset
    wheel_radius: 430 mm       # assumption: 860 mm wheels as in study Table 1
    back_to_back: 1360 mm      # standard (EN 13715 / UIC 510-2)
    axle_box_spacing: 2.0 m    # assumption
    profile: ../assets/profiles/S1002.prw  # assumption: S1002 (EN 13715)

# DCP Type 1 between the rails along the whole curve, as in
# wagon-52kmh-dcp1.yaml (dimensions: assumption, shared/reference/dcp-structures.md),
# laid along the alignment (docs/alignment.md).
containment:
  - type: 1
    offset: 0 m
    width: 0.8 m
    height: 0.20 m
    start: 150 m
    end: 700 m
    load_cell_length: 5 m

# High-speed cameras (docs/rendering.md) at the site where the wagon leaves
# the rails (station 230-250 m), placed by station and offset along the
# curve (coordinates: track): one outside the curve, one ahead looking back.
# Assumption: positions and lenses.
cameras:
  - name: side
    coordinates: track         # x: station, y: offset (> 0 left), z: height above the rail top
    position: {x: 245 m, y: -12 m, z: 7 m}    # over the 0.5 m side barrier
    look_at: {x: 245 m, y: 0 m, z: 0.6 m}
    field_of_view: 40 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 3.0 s
    end: 3.8 s
  - name: front
    coordinates: track
    position: {x: 275 m, y: -1 m, z: 2.5 m}
    look_at: {x: 245 m, y: 0 m, z: 0.8 m}
    field_of_view: 30 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 3.0 s
    end: 3.8 s

# Virtual instruments (docs/outputs.md), as in wagon-52kmh-dcp1.yaml.
instruments:
  - {name: bolster_1, type: accelerometer, body: bogie_1}
  - {name: body, type: accelerometer, body: body}

# Regression limits (docs/expect.md), generated by scripts/expect-golden.py
# from this scenario's own run: lateral deviation +-(10 % + 5 mm), peak acceleration +-(20 % + 0.5 g), DCP peak force +-15 %.
expect:
  max_lateral_deviation:
    - {point: wheelset_1, min: 888 mm, max: 1097 mm}
    - {point: wheelset_2, min: 901 mm, max: 1113 mm}
    - {point: wheelset_3, min: 887 mm, max: 1095 mm}
    - {point: wheelset_4, min: 905 mm, max: 1118 mm}
    - {point: body.front, min: 1229 mm, max: 1514 mm}
    - {point: body.centre, min: 1178 mm, max: 1451 mm}
    - {point: body.rear, min: 1224 mm, max: 1507 mm}
  peak_acceleration:
    - {sensor: bolster_1, filter: butterworth-40Hz, axis: x, min: 8.40 g, max: 13.85 g}
    - {sensor: bolster_1, filter: butterworth-40Hz, axis: y, min: 12.91 g, max: 20.61 g}
    - {sensor: bolster_1, filter: butterworth-40Hz, axis: z, min: 4.44 g, max: 7.91 g}
    - {sensor: bolster_1, filter: butterworth-180Hz, axis: x, min: 34.69 g, max: 53.28 g}
    - {sensor: bolster_1, filter: butterworth-180Hz, axis: y, min: 34.46 g, max: 52.93 g}
    - {sensor: bolster_1, filter: butterworth-180Hz, axis: z, min: 16.27 g, max: 25.66 g}
    - {sensor: body, filter: butterworth-40Hz, axis: x, min: 7.50 g, max: 12.50 g}
    - {sensor: body, filter: butterworth-40Hz, axis: y, min: 9.05 g, max: 14.83 g}
    - {sensor: body, filter: butterworth-40Hz, axis: z, min: 4.16 g, max: 7.49 g}
    - {sensor: body, filter: butterworth-180Hz, axis: x, min: 17.01 g, max: 26.77 g}
    - {sensor: body, filter: butterworth-180Hz, axis: y, min: 15.68 g, max: 24.77 g}
    - {sensor: body, filter: butterworth-180Hz, axis: z, min: 10.90 g, max: 17.60 g}
  dcp_peak_force: {min: 31 kN, max: 43 kN}
  contained: false
