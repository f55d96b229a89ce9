# expect: <file>:27:65: expect.peak_acceleration[0].max: unit 'm' is a length (expected an acceleration [m/s^2])
# A peak-acceleration limit given as a length.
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
instruments:
  - {name: bolster, type: accelerometer, body: bogie_1}
expect:
  peak_acceleration:
    - {sensor: bolster, filter: butterworth-40Hz, axis: y, max: 6 m}
