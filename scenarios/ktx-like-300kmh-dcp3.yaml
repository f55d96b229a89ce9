# The KTX-like trainset of ktx-like-300kmh-straight.yaml (docs/model.md,
# "Secondary suspension") at its 300 km/h line speed, derailed by the
# study's device stretched for the speed onto DCP Type 3 walls: issue 16's
# derailment at line speed. The study's conclusion asks for high-speed
# trains next (Song, Kim, Koo, Lim, Appl. Sci. 2020, 10, 118, s. 5).
# The train and track are those of the straight scenario; every value is
# an assumption unless marked there. docs/derailment.md has the results.
name: ktx-like-300kmh-dcp3
description: KTX-like power car and four articulated trailers at 300 km/h, derailed by the stretched study device onto DCP Type 3 walls.

simulation:
  duration: 2 s
  # The step the outcome needs (assumption, measured): at 300 km/h a wheel
  # moves 42 mm a step at 0.5 ms, too coarse for its strikes on the
  # sleepers' edges; the 60-case sweep's Type 1 containment is 12 % at
  # 0.5 ms and 53 / 60 % at 0.25 / 0.125 ms (docs/derailment.md, "300 km/h").
  time_step: 0.25 ms

output:
  timeseries_rate: 500 Hz

track:
  length: 450 m                # 3 s at 300 km/h is 250 m, plus the train
  gauge: 1435 mm
  friction: 0.3
  rail:
    profile: ../assets/profiles/60E1_1in40.prr
  sleepers:
    spacing: 650 mm
  fasteners:
    distance_from_rail: 155 mm

vehicle:
  name: KTX-like trainset
  speed: 300 km/h              # KTX line speed (published)
  start_position: 130 m        # centre of the power car
  # The default car: an articulated trailer (used by train.cars below).
  body: &trailer_body
    mass: 24 t                 # assumption: trailer body with passengers; 15.3 t axle load on a Jacobs bogie
    inertia: {ixx: 35e3 kg*m^2, iyy: 717e3 kg*m^2, izz: 716e3 kg*m^2}  # assumption: uniform 18.7 x 2.9 x 3.0 m box
    cg_height: 1.6 m           # assumption
    bogie_centres: 18.7 m      # TGV/KTX-I trailer (published)
    length: 18.7 m             # articulated: the bodies meet over the Jacobs bogies
    width: 2.9 m
    height: 2.2 m              # assumption: collision envelope from 0.5 m above the rail
    secondary:
      air_springs:
        spacing: 2.0 m                   # assumption
        height: 0.9 m                    # assumption
        vertical_stiffness: 0.6 MN/m     # assumption: 1.1 Hz body bounce on a Jacobs bogie (12 t a spring)
        lateral_stiffness: 0.15 MN/m     # assumption
        longitudinal_stiffness: 0.15 MN/m  # assumption
        vertical_damping: 20 kN*s/m      # assumption: orifice damping
        vertical_travel: 60 mm           # assumption
        lateral_clearance: 40 mm         # assumption: bump stop free play
        stop_stiffness: 5 MN/m           # assumption
      traction_stiffness: 5 MN/m         # assumption: traction rod
      anti_roll_stiffness: 2 MN*m/rad    # assumption
      lateral_damper: &lateral_damper {damping: 30 kN*s/m, height: 0.9 m}  # assumption
      yaw_dampers: &yaw_dampers          # assumption: one each side, as on TGV/ICE bogies
        spacing: 2.6 m
        height: 0.9 m
        damping: 400 kN*s/m
        series_stiffness: 8 MN/m         # end bushes
        blow_off_force: 12 kN
        blow_off_damping: 20 kN*s/m
  bogie:
    kind: welded
    wheelbase: 3.0 m           # TGV/KTX-I bogies (published)
    frame:
      mass: 3.0 t              # assumption: trailer bogie frame with brakes
      inertia: {ixx: 1625 kg*m^2, iyy: 3125 kg*m^2, izz: 4625 kg*m^2}  # assumption: uniform 3.5 x 2.5 x 0.5 m box
      cg_height: 0.6 m
      length: 3.5 m
      width: 2.5 m
      height: 0.4 m
    primary:
      coils:
        - {stiffness: 1.2 MN/m, free_length: 300 mm, solid_height: 200 mm}  # assumption: one coil per axle box
      vertical_damping: 15 kN*s/m      # assumption
      longitudinal_stiffness: 20 MN/m  # assumption: axle-box guidance
      lateral_stiffness: 5 MN/m        # assumption: axle-box guidance
  wheelset:
    mass: 1.9 t                # assumption
    inertia: {ixx: 1000 kg*m^2, iyy: 150 kg*m^2, izz: 1000 kg*m^2}  # assumption
    wheel_radius: 460 mm       # 920 mm wheels (TGV/KTX-I, published)
    back_to_back: 1360 mm
    axle_box_spacing: 2.0 m
    profile: ../assets/profiles/S1002.prw

train:
  cars:
    - name: power car
      count: 1
      body:
        mass: 53 t             # assumption: 68 t power car less two 7.5 t motor bogies
        inertia: {ixx: 92e3 kg*m^2, iyy: 2.19e6 kg*m^2, izz: 2.17e6 kg*m^2}  # assumption: uniform 22 x 2.9 x 3.5 m box
        cg_height: 1.7 m       # assumption
        bogie_centres: 14 m    # assumption, of the order of a TGV power car's
        length: 22.5 m         # TGV/KTX-I power car (published, rounded)
        width: 2.9 m
        height: 2.4 m          # assumption: collision envelope from 0.5 m above the rail
        secondary:
          air_springs:
            spacing: 2.0 m
            height: 0.9 m
            vertical_stiffness: 0.9 MN/m     # assumption: 13.3 t per bogie, ~1.2 Hz
            lateral_stiffness: 0.3 MN/m
            longitudinal_stiffness: 0.3 MN/m
            vertical_damping: 40 kN*s/m
            vertical_travel: 60 mm
            lateral_clearance: 40 mm
            stop_stiffness: 5 MN/m
          traction_stiffness: 5 MN/m
          anti_roll_stiffness: 4 MN*m/rad  # assumption
          lateral_damper: *lateral_damper
          yaw_dampers: *yaw_dampers
      bogie:
        kind: welded
        wheelbase: 3.0 m
        frame:
          mass: 3.7 t          # assumption: motor bogie frame with traction motors
          inertia: {ixx: 2000 kg*m^2, iyy: 3850 kg*m^2, izz: 5700 kg*m^2}  # assumption
          cg_height: 0.6 m
          length: 3.5 m
          width: 2.5 m
          height: 0.4 m
        primary:
          coils:
            - {stiffness: 1.6 MN/m, free_length: 300 mm, solid_height: 200 mm}  # assumption
          vertical_damping: 20 kN*s/m
          longitudinal_stiffness: 20 MN/m
          lateral_stiffness: 5 MN/m
    - {name: end trailer, count: 1}
    - {name: trailer, count: 3, articulated: true}
  coupler:                     # power car to the rake (assumption: Scharfenberg-type bar)
    gap: 1.0 m
    height: 1.0 m
    slack: 5 mm
    stiffness: 30 MN/m
    damping: 300 kN*s/m

# The study's device (wagon-52kmh-dcp1.yaml) stretched along the track by
# the speed ratio 300/52 = 5.77, so that the wheel meets it with the study's
# lateral and vertical speeds (a 7 deg guide at 52 km/h pushes the wheel at
# 1.8 m/s; the unstretched device at 300 km/h would at 10 m/s, and its
# 0.8 m ramp would throw the wheel up at 4 m/s). Assumption: the study does
# not describe its device (docs/derailment.md), and no device is known
# that derails a train at 300 km/h; this one stands for a lateral kick of
# the leading wheelset of the study's size. Just ahead of the power car's
# nose (at 141.25 m).
derailment_device:
  position: 142 m
  side: left
  height: 40 mm
  ramp_length: 4.6 m           # 0.8 m x 5.77
  plateau_length: 8.7 m        # 1.5 m x 5.77
  guide_angle: 1.2 deg         # atan(tan 7 deg / 5.77)
  guide_length: 9.3 m          # 1.6 m x 5.77
  guide_max_force: 200 kN      # as in ktx-like-150kmh-dcp1.yaml

# DCP Type 3 on both sides, guiding the axles, as in wagon-52kmh-dcp3.yaml
# but 0.45 m high instead of 0.60 m: the trainset's car bodies (2.9 m wide,
# their envelope from 0.5 m above the rail) must pass over it. Its face at
# 1.2 m from the centre line meets the axle box (centre 0.46 m up, 1.0 m
# out) of a wheelset that has left its rails. Assumption.
containment:
  - type: 3
    side: both
    offset: 1.2 m
    width: 0.25 m
    height: 0.45 m
    start: 2 m
    end: 445 m
    load_cell_length: 5 m

# High-speed cameras at the derailment site (docs/rendering.md), as in the
# study's footage. Assumption: positions and lenses.
cameras:
  - name: side
    position: {x: 160 m, y: -12 m, z: 4.5 m}
    look_at: {x: 160 m, y: 0 m, z: 0.6 m}
    field_of_view: 40 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 0.1 s
    end: 0.9 s
  - name: front
    position: {x: 260 m, y: 0 m, z: 3.0 m}
    look_at: {x: 160 m, y: 0 m, z: 0.8 m}
    field_of_view: 20 deg
    width: 1280
    height: 720
    frame_rate: 500 Hz
    start: 0.1 s
    end: 0.9 s

instruments:
  - {name: power_car, type: accelerometer, body: car_1.body}
  - {name: trailer_1, type: accelerometer, body: car_2.body}
instrument_rate: 1000 Hz

# Regression limits (docs/expect.md), generated by scripts/expect-golden.py
# from this scenario's own run: lateral deviation +-(10 % + 5 mm), peak acceleration +-(20 % + 0.5 g), DCP peak force +-15 %.
expect:
  max_lateral_deviation:
    - {point: car_1.wheelset_1, min: 330 mm, max: 414 mm}
    - {point: car_1.wheelset_2, min: 273 mm, max: 345 mm}
    - {point: car_1.wheelset_3, min: 307 mm, max: 386 mm}
    - {point: car_1.wheelset_4, min: 276 mm, max: 349 mm}
    - {point: car_2.wheelset_1, min: 337 mm, max: 423 mm}
    - {point: car_2.wheelset_2, min: 324 mm, max: 407 mm}
    - {point: car_2.wheelset_3, min: 322 mm, max: 404 mm}
    - {point: car_2.wheelset_4, min: 303 mm, max: 382 mm}
    - {point: car_3.wheelset_3, min: 306 mm, max: 385 mm}
    - {point: car_3.wheelset_4, min: 295 mm, max: 372 mm}
    - {point: car_4.wheelset_3, min: 313 mm, max: 393 mm}
    - {point: car_4.wheelset_4, min: 305 mm, max: 384 mm}
    - {point: car_5.wheelset_3, min: 310 mm, max: 391 mm}
    - {point: car_5.wheelset_4, min: 294 mm, max: 370 mm}
    - {point: car_1.body.front, min: 170 mm, max: 219 mm}
    - {point: car_1.body.centre, min: 187 mm, max: 240 mm}
    - {point: car_1.body.rear, min: 208 mm, max: 266 mm}
    - {point: car_2.body.front, min: 307 mm, max: 386 mm}
    - {point: car_2.body.centre, min: 237 mm, max: 301 mm}
    - {point: car_2.body.rear, min: 291 mm, max: 366 mm}
    - {point: car_3.body.front, min: 241 mm, max: 305 mm}
    - {point: car_3.body.centre, min: 217 mm, max: 276 mm}
    - {point: car_3.body.rear, min: 250 mm, max: 317 mm}
    - {point: car_4.body.front, min: 219 mm, max: 279 mm}
    - {point: car_4.body.centre, min: 196 mm, max: 251 mm}
    - {point: car_4.body.rear, min: 248 mm, max: 314 mm}
    - {point: car_5.body.front, min: 254 mm, max: 321 mm}
    - {point: car_5.body.centre, min: 152 mm, max: 197 mm}
    - {point: car_5.body.rear, min: 211 mm, max: 269 mm}
  peak_acceleration:
    - {sensor: power_car, filter: butterworth-40Hz, axis: x, min: 0.46 g, max: 1.93 g}
    - {sensor: power_car, filter: butterworth-40Hz, axis: y, min: 0.05 g, max: 1.32 g}
    - {sensor: power_car, filter: butterworth-40Hz, axis: z, min: 1.65 g, max: 3.72 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: x, min: 2.50 g, max: 5.00 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: y, min: 0.65 g, max: 2.22 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: z, min: 8.32 g, max: 13.74 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: x, min: 0.56 g, max: 2.10 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: y, min: 0.59 g, max: 2.13 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: z, min: 2.14 g, max: 4.45 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: x, min: 2.04 g, max: 4.30 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: y, min: 2.27 g, max: 4.65 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: z, min: 12.79 g, max: 20.44 g}
  dcp_peak_force: {min: 244 kN, max: 331 kN}
  contained: false
