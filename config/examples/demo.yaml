# The demo panel: a throttle quadrant and three gauges, all on simulated devices.
# `panelbridge demo` runs it; `panelbridge check config/examples/demo.yaml` validates it.
panel: demo

devices:
  quadrant:                 # a throttle quadrant: the lever sweeps, the landing-light switch flips
    driver: sim
    channels:
      axis.Z:   { generate: sine, period: 8, min: 40, max: 1000 }
      button.3: { generate: square, period: 6 }
  engine:                   # stands in for the sim: engine RPM and airspeed
    driver: sim
    channels:
      rpm:      { generate: sine, period: 10, min: 700, max: 2700, phase: 0.25 }
      airspeed: { generate: ramp, from: 0, to: 160, duration: 20 }
  gauges:                   # servo gauges and a lamp
    driver: sim
    outputs: [servo.0, servo.1, servo.2, lamp.0]

inputs:
  - from: quadrant/axis.Z
    to: sim/cockpit2/engine/actuators/throttle_ratio[0]
    calibrate: [[40, 0.0], [1000, 1.0]]    # the lever's raw travel -> 0..1
    deadzone: 0.01                         # dead travel at both ends
    smooth: 0.05
  - from: quadrant/button.3
    to: sim/cockpit2/switches/landing_lights_on
    mode: toggle
  - from: engine/rpm
    to: sim/cockpit2/engine/indicators/engine_speed_rpm[0]
  - from: engine/airspeed
    to: sim/cockpit2/gauges/indicators/airspeed_kts_pilot

animations:
  rpm:                      # a tachometer needle: 270 degrees for 3500 RPM, stops at both ends
    anim: |
      ANIM_begin
        ANIM_rotate_begin 0 0 -1 sim/cockpit2/engine/indicators/engine_speed_rpm[0]
          ANIM_rotate_key 0 0
          ANIM_rotate_key 3500 270
          ANIM_rotate_key 3600 270
        ANIM_rotate_end
      ANIM_end
  asi:                      # an airspeed needle on a non-linear face
    anim: |
      ANIM_begin
        ANIM_rotate_begin 0 0 -1 sim/cockpit2/gauges/indicators/airspeed_kts_pilot
          ANIM_rotate_key 0 0
          ANIM_rotate_key 40 30
          ANIM_rotate_key 100 160
          ANIM_rotate_key 160 300
          ANIM_rotate_key 200 300
        ANIM_rotate_end
      ANIM_end
  throttle:                 # the throttle lever in the 3-D cockpit: 8 cm of travel
    anim: |
      ANIM_begin
        ANIM_trans 0 0 0  0 0 -0.08  0 1 sim/cockpit2/engine/actuators/throttle_ratio[0]
      ANIM_end
  low_rpm:                  # a warning lamp, shown below 1000 RPM
    anim: |
      ANIM_begin
        ANIM_hide 0 1e9 sim/cockpit2/engine/indicators/engine_speed_rpm[0]
        ANIM_show 0 1000 sim/cockpit2/engine/indicators/engine_speed_rpm[0]
      ANIM_end

outputs:
  - from: rpm.rotation about [0, 0, -1]
    to: gauges/servo.0
    calibrate: [[0, 1000], [270, 2000]]    # degrees -> servo microseconds
    limits: [900, 2100]
    slew: 360                              # degrees per second
    deadband: 0.1
    park: 0
  - from: asi.rotation
    to: gauges/servo.1
    calibrate: [[0, 1000], [300, 2000]]
    limits: [950, 2050]
    slew: 400
    park: 0
  - from: throttle.translation.z
    to: gauges/servo.2
    calibrate: [[-0.08, 2000], [0, 1000]]  # metres of lever travel -> microseconds
    limits: [1000, 2000]
    park: 0
  - from: low_rpm.visible
    to: gauges/lamp.0
    park: 0
