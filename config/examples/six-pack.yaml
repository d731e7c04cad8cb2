# yaml-language-server: $schema=../panel.schema.json
# Gauges driven by the animations of the aircraft's own OBJ8 file (six-pack.obj beside this
# file; `obj:` paths are relative to the panel file). Each animation picks one ANIM_begin
# block of the file: by the Blender object's name XPlane2Blender writes before it, by the line
# of its ANIM_begin, by a TRIS offset it draws, or by a dataref its commands read.
#   panelbridge check config/examples/six-pack.yaml
panel: six-pack

devices:
  airdata:                   # stands in for X-Plane: airspeed, altitude and gear
    driver: sim
    channels:
      ias:  { generate: sine, period: 20, min: 0, max: 160 }
      alt:  { generate: ramp, from: 0, to: 12000, duration: 60 }
      gear: { generate: square, period: 15 }
  gauges:
    driver: sim
    outputs: [servo.asi, stepper.alt100, stepper.alt1000, lamp.gear]

inputs:
  - from: airdata/ias
    to: sim/cockpit2/gauges/indicators/airspeed_kts_pilot
  - from: airdata/alt
    to: sim/cockpit2/gauges/indicators/altitude_ft_pilot
  - from: airdata/gear
    to: sim/flightmodel2/gear/deploy_ratio[0]

animations:
  asi:      { obj: six-pack.obj, block: { name: "Airspeed Needle" } }
  alt100:   { obj: six-pack.obj, block: { line: 27 } }    # the nested block (its ANIM_begin is line 27)
  alt1000:  { obj: six-pack.obj, block: { tris: 24 } }
  gear:     { obj: six-pack.obj, block: { dataref: "sim/flightmodel2/gear/deploy_ratio[0]" } }

outputs:
  - from: asi.rotation
    to: gauges/servo.asi
    calibrate: [[0, 1000], [300, 2000]]
    limits: [1000, 2000]
    slew: 400
  - from: alt100.rotation about [0, 0, -1]
    to: gauges/stepper.alt100
    calibrate: [[0, 0], [360, 4096]]    # degrees -> stepper steps
  - from: alt1000.rotation
    to: gauges/stepper.alt1000
    calibrate: [[0, 0], [360, 4096]]
  - from: gear.visible
    to: gauges/lamp.gear
    on_stale: hold
