# yaml-language-server: $schema=../panel.schema.json
# A radio and gear panel on an Arduino Mega running the MobiFlight firmware (as MobiFlight
# Connector flashes it): COM1 active and standby on an 8-digit MAX7219 module and a 16x2 LCD,
# a tuning knob and a flip-flop button, the transponder code on a 4-digit TM1637, the gear lamp,
# a flaps indicator on a servo, a vertical-speed needle on a stepper, the panel lights on a pot.
#   panelbridge check config/examples/mobiflight-radio.yaml    (no board needed)
#   panelbridge devices                                        (the board's port, serial, config)
# The board: entries are uploaded to the board (and saved in its EEPROM) only when they differ
# from what it holds; without board: the config MobiFlight Connector stored there is used.
panel: mobiflight-radio

sim:
  xplane: { host: auto, rate_hz: 30 }

devices:
  radio:
    driver: mobiflight
    port: /dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_85734323430351F0B1E1-if00
    # match: { serial: SN-CB1-568 }   # instead of port: the board's MobiFlight serial
    board:
      - { button: Flip, pin: 22 }
      - { encoder: Tune, pins: [24, 26], type: 1 }
      - { analog: Lights, pin: A0, sensitivity: 5 }
      - { output: GearLamp, pin: 13 }
      - { servo: Flaps, pin: 9 }
      - { stepper: Vsi, pins: [30, 31, 32, 33], home: 34 }
      - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 8, brightness: 10 }
      - { segment: Xpdr, pins: { data: 44, clk: 45 }, chip: tm1637, digits: 4, brightness: 8 }
      - { lcd: Lcd1, address: 0x27, columns: 16, lines: 2 }

inputs:
  - { from: radio/button.Flip, command: sim/radios/com1_standy_flip }
  # 25 kHz a detent (the encoder's up/down pulses), within the COM band.
  - encoder: { up: radio/encoder.Tune.up, down: radio/encoder.Tune.down, step: 25, accel: [[0, 1], [10, 4]], min: 118000, max: 137000 }
    to: sim/cockpit2/radios/actuators/com1_standby_frequency_hz_833
  - { from: radio/analog.Lights, to: "sim/cockpit2/switches/instrument_brightness_ratio[0]", calibrate: [[0, 0], [1023, 1]], smooth: 0.1 }

outputs:
  # Numbers and text: dashes while X-Plane's value is unknown or stale, never an old number.
  - from: sim/cockpit2/radios/actuators/com1_frequency_hz_833
    to: radio/segment.Com1
    format: "%07.3f"
    calibrate: [[0, 0], [1000000, 1000]]    # kHz -> MHz
  - from: sim/cockpit2/radios/actuators/transponder_code
    to: radio/segment.Xpdr
    format: "%04.0f"
  - to: radio/lcd.Lcd1
    format:
      - "COM1 {sim/cockpit2/radios/actuators/com1_frequency_hz_833*0.001:%07.3f}"
      - "STBY {sim/cockpit2/radios/actuators/com1_standby_frequency_hz_833*0.001:%07.3f}"
  # Lamps, needles.
  - { from: sim/cockpit2/controls/gear_handle_down, to: radio/output.GearLamp, threshold: 0.5 }
  - { from: sim/cockpit2/controls/flap_handle_deploy_ratio, to: radio/servo.Flaps, calibrate: [[0, 10], [1, 170]], slew: 0.5, park: 0 }
  - { from: sim/cockpit2/gauges/indicators/vvi_fpm_pilot, to: radio/stepper.Vsi, calibrate: [[-2000, -400], [2000, 400]], limits: [-400, 400], park: 0 }
