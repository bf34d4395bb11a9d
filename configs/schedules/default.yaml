# Automatic motion adjustment: which washout set for which flight phase. First match wins;
# `default` when none does. The washout ramps every switch through eq. (5), so the pilot does
# not feel it. Set files are relative to this file.
sets:
  in-flight: ../washout/AW4G.yaml
  ground: ../washout/GROUND.yaml
  turbulence: ../washout/TURBULENCE.yaml
rules:
  - {phase: touchdown, touchdown: true, set: ground}
  - {phase: on-ground, on_ground: true, set: ground}
  - {phase: turbulence, turbulence_at_least: 1.5, set: turbulence}
default: in-flight
