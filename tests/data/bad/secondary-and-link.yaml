# expect: <file>:14:11: vehicle.body.link: a body with a secondary suspension has no centre pivot or side bearers (expected link or secondary, not both)
# A body given both a centre pivot link and a secondary suspension.
name: corpus-base
simulation:
  duration: 1 s
track:
  rail:
    profile: ../../../assets/profiles/60E1_1in40.prr
vehicle:
  speed: 10 m/s
  body:
    mass: 5 t
    inertia: {ixx: 4166 kg*m^2, iyy: 58835 kg*m^2, izz: 62610 kg*m^2}
    link: {pivot_height: 0.8 m}
    secondary:
      anti_roll_stiffness: 1 MN*m/rad
  bogie:
    wheelbase: 1.8 m
    frame:
      mass: 1900 kg
      inertia: {ixx: 1500 kg*m^2, iyy: 1100 kg*m^2, izz: 2500 kg*m^2}
    primary:
      coils:
        - {stiffness: 1 MN/m}
  wheelset:
    mass: 1200 kg
    inertia: {ixx: 700 kg*m^2, iyy: 120 kg*m^2, izz: 700 kg*m^2}
    profile: ../../../assets/profiles/S1002.prw
