# A touch-and-go: final approach in light turbulence, flare, touchdown bump (on_ground and
# touchdown flags), braking and runway rumble, take-off acceleration, rotation and climb-out.
name: touch-and-go
type: touch-and-go
turbulence: {intensity_mps: 0.8, altitude_m: 60, airspeed_mps: 72, seed: 7}
approach_s: 20
flare_s: 4
sink_rate_mps: 1.2
bump_g: 0.35
ground_s: 10
climb_s: 12
