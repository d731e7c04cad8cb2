# yaml-language-server: $schema=../panel.schema.json
# Every kind of input: a quadrature encoder, an up/down button pair, a multi-position switch,
# toggle, momentary and analog-threshold (hysteresis) switches and a command button, plus lamps
# driven straight from datarefs. All devices are simulated:
#   panelbridge check config/examples/switch-panel.yaml
panel: switch-panel

sim:                         # the command button's command goes to X-Plane (found by its beacon)
  xplane: { host: auto }

devices:
  ap:                        # an autopilot panel
    driver: sim
    rate_hz: 200
    channels:
      hdg.a:    { generate: square, period: 0.4 }
      hdg.b:    { generate: square, period: 0.4, phase: 0.25 }
      alt.up:   { generate: square, period: 3 }
      alt.down: { generate: none }
      btn.ap:   { generate: square, period: 8 }
      btn.test: { generate: steps, steps: [[0, 0], [5, 1], [6, 0]] }
      btn.toga: { generate: none }
  engine:                    # the magneto key and the cowl-flap lever
    driver: sim
    channels:
      mag.off:   { generate: constant, value: 0 }
      mag.right: { generate: constant, value: 0 }
      mag.left:  { generate: constant, value: 0 }
      mag.both:  { generate: constant, value: 1 }
      mag.start: { generate: constant, value: 0 }
      cowl:      { generate: ramp, from: 0, to: 1, duration: 12, repeat: true }
    faults:                  # a loose connector: the lever reads stuck for two seconds
      - { kind: stuck, at: 4, duration: 2, channel: cowl }
  annunciators:
    driver: sim
    outputs: [lamp.ap, lamp.test, lamp.starter, servo.hdg]

inputs:
  - encoder: { a: ap/hdg.a, b: ap/hdg.b, transitions: 4, step: 1, accel: [[0, 1], [10, 5]],
               min: 0, max: 360, wrap: true }
    to: sim/cockpit/autopilot/heading_mag
  - encoder: { up: ap/alt.up, down: ap/alt.down, step: 100, min: 0, max: 50000 }
    to: sim/cockpit/autopilot/altitude
  - positions: [engine/mag.off, engine/mag.right, engine/mag.left, engine/mag.both, engine/mag.start]
    values: [0, 1, 2, 3, 4]
    none: 0                  # between detents
    to: sim/cockpit2/engine/actuators/ignition_key[0]
  - from: ap/btn.ap
    to: sim/cockpit2/autopilot/servos_on
    mode: toggle             # each press flips it
  - from: ap/btn.test
    to: sim/cockpit/warnings/annunciator_test_pressed
    mode: momentary          # on while held
    on: 1
    off: 0
  - from: engine/cowl
    to: sim/cockpit2/engine/actuators/cowl_flap_ratio[0]
    mode: hysteresis         # a lever used as a switch: open above 0.6, closed below 0.4
    hysteresis: [0.4, 0.6]
  - from: ap/btn.toga
    command: sim/autopilot/take_off_go_around

animations:
  hdg_bug:                   # the heading bug on the HSI card
    anim: |
      ANIM_begin
        ANIM_rotate_begin 0 0 -1 sim/cockpit/autopilot/heading_mag
          ANIM_rotate_key 0 0
          ANIM_rotate_key 360 360
        ANIM_rotate_end
      ANIM_end
  starter:                   # the starter-engaged light: key in START
    anim: |
      ANIM_begin
        ANIM_hide 0 10 sim/cockpit2/engine/actuators/ignition_key[0]
        ANIM_show 3.5 4.5 sim/cockpit2/engine/actuators/ignition_key[0]
      ANIM_end

outputs:
  - from: sim/cockpit2/autopilot/servos_on
    to: annunciators/lamp.ap
  - from: sim/cockpit/warnings/annunciator_test_pressed
    to: annunciators/lamp.test
    on_stale: hold
  - from: starter.visible
    to: annunciators/lamp.starter
    park: 0
  - from: hdg_bug.rotation
    to: annunciators/servo.hdg
    calibrate: [[0, 1000], [360, 2000]]
    limits: [1000, 2000]
    slew: 180
