# A freight train of ten of the study's wagons (docs/model.md, "Trains"),
# coupled by couplers with draft gear, at 52 km/h: the leading wagon is
# derailed by the study's device onto a DCP Type 1 laid along the whole
# train, and the wagons behind follow it over the device.
# Each wagon is the study's (Song, Kim, Koo, Lim, Appl. Sci. 2020, 10, 118,
# Tables 6-8, s. 4.4): an empty 5 t test body on two welded bogies, as in
# wagon-52kmh-dcp1.yaml. Values marked "assumption" are not from the study.
name: freight-10car-52kmh-dcp1
description: Ten coupled study wagons at 52 km/h, the leading one derailed by the device onto a DCP Type 1.

simulation:
  duration: 3 s                # the leading wagon derails at ~0.24 s; three wagons pass the device by 3 s
  time_step: 0.5 ms

output:
  timeseries_rate: 500 Hz      # 10 cars: 70 bodies; 500 rows/s keeps timeseries.csv ~40 MB

track:
  length: 200 m                # assumption: the study's 100 m test track, lengthened for a 129 m train
  gauge: 1435 mm               # study Table 6
  friction: 0.3                # study s. 2
  rail:
    profile: ../assets/profiles/60E1_1in40.prr   # assumption: 60E1, inclined 1:40 (Rheda 2000)
  sleepers:
    spacing: 650 mm            # assumption: Rheda 2000 typical
  fasteners:
    distance_from_rail: 155 mm # study 4.1

vehicle:
  name: study wagon
  speed: 52 km/h               # study 4.4: speed just before derailment
  start_position: 140 m        # centre of car 1: its front at 146 m, car 10's rear at 17 m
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


# Ten wagons front to back (car_1 ... car_10), coupled body end to body
# end. Assumptions (the study's wagon has none): an AAR-type centre-buffer
# coupler (no side buffers: the bar pushes and pulls) 0.88 m above the rail
# top with 25 mm slack and draft gear of 20 MN/m, damped to a ratio of ~0.2
# between two cars, swinging freely to 13 deg.
train:
  cars:
    - {name: study wagon, count: 10}
  coupler:
    gap: 1.0 m                 # body end to body end
    height: 0.88 m
    slack: 25 mm
    stiffness: 20 MN/m
    damping: 300 kN*s/m
    max_angle: 13 deg

# The study's device, 1 m ahead of the leading wheelset (as in wagon-52kmh-dcp1).
derailment_device:
  position: 147 m
  side: left
  height: 40 mm
  ramp_length: 0.8 m
  plateau_length: 1.5 m
  guide_angle: 7 deg
  guide_length: 1.6 m
  guide_max_force: 200 kN

# DCP Type 1 as in wagon-52kmh-dcp1.yaml, along the whole train and beyond.
containment:
  - type: 1
    offset: 0 m
    width: 0.8 m
    height: 0.20 m
    start: 10 m
    end: 195 m
    load_cell_length: 5 m


# High-speed cameras (docs/rendering.md) at the derailment site, as in the
# study's footage. Assumption: positions and lenses. The leading wagon passes x = 150 m between t = 0.2 s and 1.2 s.
cameras:
  - name: side
    position: {x: 150 m, y: -10 m, z: 4.5 m}
    look_at: {x: 150 m, y: 0 m, z: 0.6 m}
    field_of_view: 35 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 0.2 s
    end: 1.2 s
  - name: front
    position: {x: 172 m, y: 0 m, z: 3.0 m}
    look_at: {x: 150 m, y: 0 m, z: 0.8 m}
    field_of_view: 30 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 0.2 s
    end: 1.2 s

# Assumption: accelerometers at the centres of gravity of the leading
# wagon's body and front bogie, and of the third wagon's body.
instruments:
  - {name: car_1_bogie_1, type: accelerometer, body: car_1.bogie_1}
  - {name: car_1_body, type: accelerometer, body: car_1.body}
  - {name: car_3_body, type: accelerometer, body: car_3.body}
instrument_rate: 1000 Hz

# Regression limits (docs/expect.md), generated by scripts/expect-golden.py
# from this scenario's own run: lateral deviation +-(10 % + 5 mm), peak acceleration +-(20 % + 0.5 g), DCP peak force +-15 %.
expect:
  max_lateral_deviation:
    - {point: car_1.wheelset_1, min: 1554 mm, max: 1911 mm}
    - {point: car_1.wheelset_2, min: 419 mm, max: 523 mm}
    - {point: car_1.wheelset_3, min: 279 mm, max: 352 mm}
    - {point: car_1.wheelset_4, min: 263 mm, max: 333 mm}
    - {point: car_2.wheelset_1, min: 231 mm, max: 294 mm}
    - {point: car_2.wheelset_2, min: 333 mm, max: 418 mm}
    - {point: car_2.wheelset_3, min: 209 mm, max: 267 mm}
    - {point: car_2.wheelset_4, min: 218 mm, max: 278 mm}
    - {point: car_3.wheelset_1, min: 239 mm, max: 304 mm}
    - {point: car_3.wheelset_2, min: 218 mm, max: 278 mm}
    - {point: car_3.wheelset_3, min: 198 mm, max: 253 mm}
    - {point: car_3.wheelset_4, min: 191 mm, max: 244 mm}
    - {point: car_4.wheelset_1, min: 1 mm, max: 12 mm}
    - {point: car_4.wheelset_2, min: 1 mm, max: 12 mm}
    - {point: car_4.wheelset_3, min: 0 mm, max: 9 mm}
    - {point: car_4.wheelset_4, min: 0 mm, max: 9 mm}
    - {point: car_5.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_5.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_5.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_5.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_6.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_6.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_6.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_6.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_7.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_7.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_7.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_7.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_8.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_8.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_8.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_8.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_9.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_9.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_9.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_9.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_10.wheelset_1, min: 0 mm, max: 5 mm}
    - {point: car_10.wheelset_2, min: 0 mm, max: 5 mm}
    - {point: car_10.wheelset_3, min: 0 mm, max: 5 mm}
    - {point: car_10.wheelset_4, min: 0 mm, max: 5 mm}
    - {point: car_1.body.front, min: 1190 mm, max: 1465 mm}
    - {point: car_1.body.centre, min: 504 mm, max: 627 mm}
    - {point: car_1.body.rear, min: 276 mm, max: 349 mm}
    - {point: car_2.body.front, min: 228 mm, max: 290 mm}
    - {point: car_2.body.centre, min: 183 mm, max: 234 mm}
    - {point: car_2.body.rear, min: 190 mm, max: 244 mm}
    - {point: car_3.body.front, min: 221 mm, max: 281 mm}
    - {point: car_3.body.centre, min: 69 mm, max: 95 mm}
    - {point: car_3.body.rear, min: 126 mm, max: 165 mm}
    - {point: car_4.body.front, min: 22 mm, max: 38 mm}
    - {point: car_4.body.centre, min: 3 mm, max: 15 mm}
    - {point: car_4.body.rear, min: 6 mm, max: 19 mm}
    - {point: car_5.body.front, min: 0 mm, max: 6 mm}
    - {point: car_5.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_5.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_6.body.front, min: 0 mm, max: 5 mm}
    - {point: car_6.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_6.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_7.body.front, min: 0 mm, max: 5 mm}
    - {point: car_7.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_7.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_8.body.front, min: 0 mm, max: 5 mm}
    - {point: car_8.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_8.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_9.body.front, min: 0 mm, max: 5 mm}
    - {point: car_9.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_9.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_10.body.front, min: 0 mm, max: 5 mm}
    - {point: car_10.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_10.body.rear, min: 0 mm, max: 5 mm}
  peak_acceleration:
    - {sensor: car_1_bogie_1, filter: butterworth-40Hz, axis: x, min: 6.52 g, max: 11.03 g}
    - {sensor: car_1_bogie_1, filter: butterworth-40Hz, axis: y, min: 9.42 g, max: 15.38 g}
    - {sensor: car_1_bogie_1, filter: butterworth-40Hz, axis: z, min: 13.48 g, max: 21.47 g}
    - {sensor: car_1_bogie_1, filter: butterworth-180Hz, axis: x, min: 23.12 g, max: 35.93 g}
    - {sensor: car_1_bogie_1, filter: butterworth-180Hz, axis: y, min: 21.68 g, max: 33.77 g}
    - {sensor: car_1_bogie_1, filter: butterworth-180Hz, axis: z, min: 39.06 g, max: 59.84 g}
    - {sensor: car_1_body, filter: butterworth-40Hz, axis: x, min: 4.92 g, max: 8.64 g}
    - {sensor: car_1_body, filter: butterworth-40Hz, axis: y, min: 4.14 g, max: 7.45 g}
    - {sensor: car_1_body, filter: butterworth-40Hz, axis: z, min: 4.38 g, max: 7.82 g}
    - {sensor: car_1_body, filter: butterworth-180Hz, axis: x, min: 16.49 g, max: 25.98 g}
    - {sensor: car_1_body, filter: butterworth-180Hz, axis: y, min: 9.85 g, max: 16.03 g}
    - {sensor: car_1_body, filter: butterworth-180Hz, axis: z, min: 15.08 g, max: 23.86 g}
    - {sensor: car_3_body, filter: butterworth-40Hz, axis: x, min: 1.97 g, max: 4.21 g}
    - {sensor: car_3_body, filter: butterworth-40Hz, axis: y, min: 3.51 g, max: 6.51 g}
    - {sensor: car_3_body, filter: butterworth-40Hz, axis: z, min: 1.04 g, max: 2.81 g}
    - {sensor: car_3_body, filter: butterworth-180Hz, axis: x, min: 5.13 g, max: 8.95 g}
    - {sensor: car_3_body, filter: butterworth-180Hz, axis: y, min: 8.60 g, max: 14.15 g}
    - {sensor: car_3_body, filter: butterworth-180Hz, axis: z, min: 4.75 g, max: 8.37 g}
  dcp_peak_force: {min: 2228 kN, max: 3014 kN}
  contained: false
