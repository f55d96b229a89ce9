# The KTX-like trainset of ktx-like-300kmh-straight.yaml (docs/model.md,
# "Secondary suspension") at its 300 km/h line speed, derailed by the
# study's device stretched for the speed onto DCP Type 2 walls: issue 16's
# derailment at line speed. The study's conclusion asks for high-speed
# trains next (Song, Kim, Koo, Lim, Appl. Sci. 2020, 10, 118, s. 5).
# The train and track are those of the straight scenario; every value is
# an assumption unless marked there. docs/derailment.md has the results.
name: ktx-like-300kmh-dcp2
description: KTX-like power car and four articulated trailers at 300 km/h, derailed by the stretched study device onto DCP Type 2 walls.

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

# DCP Type 2 on both sides outside the rails, as in wagon-52kmh-dcp2.yaml.
containment:
  - type: 2
    side: both
    offset: 1.15 m
    width: 0.15 m
    height: 0.30 m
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
    - {point: car_1.wheelset_1, min: 336 mm, max: 422 mm}
    - {point: car_1.wheelset_2, min: 353 mm, max: 443 mm}
    - {point: car_1.wheelset_3, min: 394 mm, max: 492 mm}
    - {point: car_1.wheelset_4, min: 306 mm, max: 385 mm}
    - {point: car_2.wheelset_1, min: 344 mm, max: 432 mm}
    - {point: car_2.wheelset_2, min: 347 mm, max: 435 mm}
    - {point: car_2.wheelset_3, min: 395 mm, max: 494 mm}
    - {point: car_2.wheelset_4, min: 376 mm, max: 471 mm}
    - {point: car_3.wheelset_3, min: 397 mm, max: 496 mm}
    - {point: car_3.wheelset_4, min: 385 mm, max: 482 mm}
    - {point: car_4.wheelset_3, min: 563 mm, max: 699 mm}
    - {point: car_4.wheelset_4, min: 429 mm, max: 536 mm}
    - {point: car_5.wheelset_3, min: 639 mm, max: 792 mm}
    - {point: car_5.wheelset_4, min: 416 mm, max: 519 mm}
    - {point: car_1.body.front, min: 356 mm, max: 447 mm}
    - {point: car_1.body.centre, min: 302 mm, max: 380 mm}
    - {point: car_1.body.rear, min: 377 mm, max: 472 mm}
    - {point: car_2.body.front, min: 290 mm, max: 365 mm}
    - {point: car_2.body.centre, min: 346 mm, max: 435 mm}
    - {point: car_2.body.rear, min: 427 mm, max: 534 mm}
    - {point: car_3.body.front, min: 431 mm, max: 538 mm}
    - {point: car_3.body.centre, min: 425 mm, max: 531 mm}
    - {point: car_3.body.rear, min: 425 mm, max: 530 mm}
    - {point: car_4.body.front, min: 444 mm, max: 554 mm}
    - {point: car_4.body.centre, min: 450 mm, max: 561 mm}
    - {point: car_4.body.rear, min: 473 mm, max: 589 mm}
    - {point: car_5.body.front, min: 507 mm, max: 631 mm}
    - {point: car_5.body.centre, min: 517 mm, max: 643 mm}
    - {point: car_5.body.rear, min: 530 mm, max: 659 mm}
  peak_acceleration:
    - {sensor: power_car, filter: butterworth-40Hz, axis: x, min: 0.02 g, max: 1.28 g}
    - {sensor: power_car, filter: butterworth-40Hz, axis: y, min: 0.46 g, max: 1.94 g}
    - {sensor: power_car, filter: butterworth-40Hz, axis: z, min: 0.01 g, max: 1.27 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: x, min: 0.09 g, max: 1.38 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: y, min: 0.46 g, max: 1.95 g}
    - {sensor: power_car, filter: butterworth-180Hz, axis: z, min: 0.29 g, max: 1.69 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: x, min: 0.23 g, max: 1.59 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: y, min: 1.23 g, max: 3.10 g}
    - {sensor: trailer_1, filter: butterworth-40Hz, axis: z, min: 2.82 g, max: 5.48 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: x, min: 0.84 g, max: 2.52 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: y, min: 1.35 g, max: 3.28 g}
    - {sensor: trailer_1, filter: butterworth-180Hz, axis: z, min: 4.67 g, max: 8.25 g}
  dcp_peak_force: {min: 265 kN, max: 359 kN}
  contained: false
