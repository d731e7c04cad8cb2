# yaml-language-server: $schema=../panel.schema.json
# A Cessna 172 throttle quadrant, a COM1 frequency knob and an RPM gauge: the sample panel of
# the panel-file design, on simulated devices so that it runs anywhere:
#   panelbridge check config/examples/c172-throttle.yaml
#   panelbridge run --config config/examples/c172-throttle.yaml --duration 10
# For real hardware replace each `driver: sim` (and its generated channels) by the device's
# real driver; the inputs, animations and outputs stay as they are.
panel: c172-throttle

devices:
  quadrant:                  # the throttle lever and the landing-light switch
    driver: sim
    # read_every_ms: 8         # the default (here and on a real 1 kHz USB throttle, driver: hid):
                               # its reports read in bursts, an eighth of the wake-ups, at most
                               # 8 ms later; 0 reads each report as it comes
    channels:
      axis.Z:   { generate: sine, period: 4, min: 0, max: 1023 }
      button.3: { generate: square, period: 6 }
  knobs:                     # a quadrature encoder: two square waves a quarter period apart
    driver: sim
    channels:
      line.4: { generate: square, period: 0.5 }
      line.5: { generate: square, period: 0.5, phase: 0.25 }
  engine:                    # stands in for X-Plane's engine RPM; delete with a sim connected
    driver: sim
    channels:
      rpm: { generate: sine, period: 10, min: 700, max: 2700 }
  gauges:                    # the tachometer's servo
    driver: sim
    outputs: [servo.0]

inputs:
  - from: quadrant/axis.Z
    to: sim/cockpit2/engine/actuators/throttle_ratio[0]
    calibrate: [[0, 0.0], [1023, 1.0]]   # raw lever counts -> throttle ratio
    deadzone: 0.01
    smooth: 0.05
  - from: quadrant/button.3
    to: sim/cockpit2/switches/landing_lights_on
  - encoder: { a: knobs/line.4, b: knobs/line.5, step: 25, accel: [[0, 1], [20, 5]] }
    to: sim/cockpit/radios/com1_freq_hz
  - from: engine/rpm
    to: sim/cockpit2/engine/indicators/engine_speed_rpm[0]

animations:
  rpm: { anim: "ANIM_begin\nANIM_rotate 0 0 -1 0 270 0 3500 sim/cockpit2/engine/indicators/engine_speed_rpm[0]\nANIM_end" }

outputs:
  - from: rpm.rotation
    to: gauges/servo.0
    calibrate: [[0, 1000], [270, 2000]]  # needle degrees -> servo microseconds
    limits: [900, 2100]
    slew: 360
    deadband: 0.1
    park: 0
