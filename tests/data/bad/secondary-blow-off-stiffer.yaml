# expect: <file>:15:84: vehicle.body.secondary.lateral_damper.blow_off_damping: 60000 N*s/m is out of range (expected blow_off_damping <= damping = 30000 N*s/m)
# A damper whose damping rises above its blow-off force.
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
    secondary:
      lateral_damper: {damping: 30 kN*s/m, blow_off_force: 5 kN, blow_off_damping: 60 kN*s/m}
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
