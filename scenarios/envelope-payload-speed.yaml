# The stability envelope over payload mass and arm speed: the manipulator of manipulator.yaml
# hovers at 10 m for 10 s while its arm swings (theta1 back and forth over its whole range,
# theta2 and theta3 sines, all starting at rest), carrying a payload of `arm.bodies[3].mass`
# (the `load` body at the tip of link 2, 7 kg in the base; 0 kg is no payload) with every
# joint's motion run `run.arm_speed` times as fast (1: as written here; 4: four times the
# frequencies). A point passes when the run completes inside `envelope:`.
#
# The sweep of docs/stability-envelope.md (90 runs, well under two minutes on 2 cores):
#
#   hexsim sweep scenarios/envelope-payload-speed.yaml \
#     --grid 'arm.bodies[3].mass=0:10:6' --grid run.arm_speed=0.25,0.5,1,2,4 \
#     --controllers pid,cascade,cascade-mp=cascade+cascade.use_massprops=true \
#     --out build/envelope --doc docs/stability-envelope.md
#
# (scripts/stability-envelope runs it.) Schema: docs/scenario.md.
base: hover-arm.yaml

name: envelope-payload-speed
description: "payload mass x arm speed x controller: where the manipulator's hover stays inside its stability envelope"

run:
  duration: 10                    # s
  arm_speed: 1                    # 1, factor on the speed of every joint's motion (swept)

motion:                           # deg, at arm_speed 1
  theta1:                         # base turn: 0 -> 360 -> 0 deg in 20 s
    kind: sine
    offset: 180
    amplitude: 180
    freq: 0.05                    # Hz
    phase: -90                    # deg: starts at 0 deg, at rest
  theta2:                         # shoulder: -30 .. -150 deg, 10 s period (as in hover-arm)
    kind: sine
    offset: -90
    amplitude: 60
    freq: 0.1                     # Hz
    phase: 90
  theta3:                         # elbow: 90 .. -90 deg, 6.7 s period (as in hover-arm)
    kind: sine
    offset: 0
    amplitude: 90
    freq: 0.15                    # Hz
    phase: 90

envelope:                         # the pass criterion, over the whole run
  max_tilt_deg: 15                # deg, z_B from the vertical
  max_position_error_m: 5         # m, O from its reference (north, east, altitude)
  max_saturation_s: 0.5           # s, total time with any rotor command at a limit
