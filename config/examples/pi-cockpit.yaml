# yaml-language-server: $schema=../panel.schema.json
# A small cockpit on a Raspberry Pi: switches, a heading knob and a key matrix on GPIO, lamps
# on GPIO, airspeed and RPM needles on servos behind a PCA9685 board, a vertical-speed needle
# on an X27.168 stepper, a trim indicator on a Pololu Maestro; X-Plane found on the network.
#   panelbridge check config/examples/pi-cockpit.yaml      (no hardware needed)
#   panelbridge devices                                    (what the Pi sees, with these keys)
#   panelbridge udev-rules --config pi-cockpit.yaml        (access for the service)
# Wiring: switches and key columns to ground (pull-ups, active low); the encoder's common to
# ground; lamps through a transistor from the GPIO line; servos on the PCA9685's channels 0 and 1;
# the X27.168 on a VID6606 (step, dir) with its /RESET as the enable line.
panel: pi-cockpit

sim:
  xplane: { host: auto, rate_hz: 30 }

devices:
  pi:
    driver: gpio
    chip: pinctrl-bcm2835          # the Pi's own GPIO by label (gpiochip0 on most Pis)
    debounce: 5ms
    inputs:
      gear:     { line: GPIO17, bias: pull-up, active_low: true }
      lights:   { line: GPIO27, bias: pull-up, active_low: true }
      hdg.a:    { line: GPIO22, bias: pull-up, active_low: true, debounce: 0 }  # the encoder
      hdg.b:    { line: GPIO23, bias: pull-up, active_low: true, debounce: 0 }
    matrix:
      keys: { rows: [GPIO5, GPIO6, GPIO13], columns: [GPIO19, GPIO26, GPIO16], scan_hz: 100 }
    outputs:
      gear_lamp:  GPIO24
      volts_lamp: GPIO25
  servos:
    driver: pca9685
    bus: /dev/i2c-1
    address: 0x40
    frequency: 50
    oscillator: 25000000           # measure your board: 27 MHz is common
    outputs: [servo.0, servo.1]
  steppers:
    driver: stepper
    chip: pinctrl-bcm2835
    motors:
      vsi: { step: GPIO20, dir: GPIO21, enable: GPIO12, enable_active: low, preset: x27.168, idle_off: 2s }
  maestro:
    driver: maestro                # native USB: no port given
    channels:
      servo.0: { speed: 40, acceleration: 10 }

inputs:
  - { from: pi/gear, to: sim/cockpit2/controls/gear_handle_down, mode: momentary }
  - { from: pi/lights, to: sim/cockpit2/switches/landing_lights_on, mode: momentary }
  - encoder: { a: pi/hdg.a, b: pi/hdg.b, transitions: 4, step: 1, min: 0, max: 360, wrap: true,
               accel: [[0, 1], [10, 5]] }
    to: sim/cockpit/autopilot/heading_mag
  - { from: pi/keys.0.0, command: sim/autopilot/heading }
  - { from: pi/keys.0.1, command: sim/autopilot/NAV }
  - { from: pi/keys.0.2, command: sim/autopilot/altitude_hold }

animations:
  asi:                             # airspeed on a non-linear face
    anim: |
      ANIM_begin
        ANIM_rotate_begin 0 0 -1 sim/cockpit2/gauges/indicators/airspeed_kts_pilot
          ANIM_rotate_key 0 0
          ANIM_rotate_key 40 30
          ANIM_rotate_key 100 160
          ANIM_rotate_key 160 300
        ANIM_rotate_end
      ANIM_end
  rpm:
    anim: |
      ANIM_begin
        ANIM_rotate 0 0 -1 0 270 0 3500 sim/cockpit2/engine/indicators/engine_speed_rpm[0]
      ANIM_end
  vsi:                             # -2000..2000 ft/min over the stepper's 315 degrees
    anim: |
      ANIM_begin
        ANIM_rotate 0 0 -1 0 315 -2000 2000 sim/cockpit2/gauges/indicators/vvi_fpm_pilot
      ANIM_end
  gear_down:                       # the green lamp: shown when the nose gear is down and locked
    anim: |
      ANIM_begin
        ANIM_show 0.99 1.01 sim/flightmodel2/gear/deploy_ratio[0]
      ANIM_end

outputs:
  - { from: asi.rotation, to: servos/servo.0, calibrate: [[0, 1000], [300, 2000]], limits: [950, 2050],
      slew: 400, deadband: 0.2, park: 0, off_when_parked: true }
  - { from: rpm.rotation, to: servos/servo.1, calibrate: [[0, 1000], [270, 2000]], limits: [950, 2050],
      slew: 360, park: 0, off_when_parked: true }
  - { from: vsi.rotation, to: steppers/vsi, slew: 300, park: 157.5 }   # park at 0 ft/min
  - { from: gear_down.visible, to: pi/gear_lamp }
  - { from: "sim/cockpit2/electrical/bus_volts[0]", to: pi/volts_lamp, threshold: 24, lit_when: below, hysteresis: 0.5 }
  - { from: sim/cockpit2/controls/elevator_trim, to: maestro/servo.0, calibrate: [[-1, 1100], [1, 1900]], park: 0 }
