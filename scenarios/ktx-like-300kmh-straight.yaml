# A KTX-like high-speed trainset (docs/model.md, "Trains" and "Secondary
# suspension") at 300 km/h on straight slab track, every wheelset started
# 3 mm off centre: the running-stability case of issue 16. The study's
# conclusion asks for high-speed trains next (Song, Kim, Koo, Lim, Appl.
# Sci. 2020, 10, 118, s. 5).
#
# A TGV-type consist as in KTX-I: a power car on two motor bogies, coupled
# to an articulated rake of trailers on Jacobs bogies. Only a power car and
# four trailers are modelled (the front of a train). Masses and dimensions
# are as in ktx-like-150kmh-dcp1.yaml; what is new is the secondary
# suspension: air springs, a traction rod, lateral and yaw dampers and an
# anti-roll bar per bogie. Values are "published-style": of the order
# published for TGV/KTX/ICE-type high-speed bogies (Iwnicki (ed.), Handbook
# of Railway Vehicle Dynamics, 2006, ch. 3 and 7; Polach, "On non-linear
# methods of bogie stability assessment", VSD 2006), not a manufacturer's
# data; every value is an assumption unless marked.
name: ktx-like-300kmh-straight
description: KTX-like power car and four articulated trailers at 300 km/h on straight track, every wheelset 3 mm off centre.

simulation:
  duration: 3 s
  time_step: 0.5 ms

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
  initial_lateral_offset: 3 mm # issue 16, must-hold 1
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

# Regression limits (docs/expect.md), generated by scripts/expect-golden.py
# from this scenario's own run: lateral deviation +-(10 % + 5 mm), peak acceleration +-(20 % + 0.5 g).
expect:
  max_lateral_deviation:
    - {point: car_1.wheelset_1, min: 0 mm, max: 8 mm}
    - {point: car_1.wheelset_2, min: 0 mm, max: 8 mm}
    - {point: car_1.wheelset_3, min: 0 mm, max: 8 mm}
    - {point: car_1.wheelset_4, min: 0 mm, max: 8 mm}
    - {point: car_2.wheelset_1, min: 0 mm, max: 8 mm}
    - {point: car_2.wheelset_2, min: 0 mm, max: 8 mm}
    - {point: car_2.wheelset_3, min: 0 mm, max: 8 mm}
    - {point: car_2.wheelset_4, min: 0 mm, max: 8 mm}
    - {point: car_3.wheelset_3, min: 0 mm, max: 8 mm}
    - {point: car_3.wheelset_4, min: 0 mm, max: 8 mm}
    - {point: car_4.wheelset_3, min: 0 mm, max: 8 mm}
    - {point: car_4.wheelset_4, min: 0 mm, max: 8 mm}
    - {point: car_5.wheelset_3, min: 0 mm, max: 8 mm}
    - {point: car_5.wheelset_4, min: 0 mm, max: 8 mm}
    - {point: car_1.body.front, min: 0 mm, max: 5 mm}
    - {point: car_1.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_1.body.rear, min: 0 mm, max: 6 mm}
    - {point: car_2.body.front, min: 0 mm, max: 5 mm}
    - {point: car_2.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_2.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_3.body.front, min: 0 mm, max: 5 mm}
    - {point: car_3.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_3.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_4.body.front, min: 0 mm, max: 5 mm}
    - {point: car_4.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_4.body.rear, min: 0 mm, max: 5 mm}
    - {point: car_5.body.front, min: 0 mm, max: 5 mm}
    - {point: car_5.body.centre, min: 0 mm, max: 5 mm}
    - {point: car_5.body.rear, min: 0 mm, max: 6 mm}
  contained: true
