# expect: <file>:24:24: materials.steel.restitution: 1.2 is out of range (expected 0 < restitution <= 1)
# A coefficient of restitution above one: an impact that gains energy.
name: corpus-base
simulation:
  duration: 1 s
track:
  rail:
    profile: ../../../assets/profiles/60E1_1in40.prr
vehicle:
  speed: 10 m/s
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
materials:
  steel: {restitution: 1.2}
