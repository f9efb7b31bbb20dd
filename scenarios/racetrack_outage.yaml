# Racetrack of scenarios/racetrack.yaml, flown 360 s: GPS (and the 15-state GPS/INS EKF) for the
# first 60 s, then GPS is jammed. INS alone and the MAN filter start from the GPS/INS solution
# at the outage, with its bias estimates, and are evaluated over the 300 s outage.
name: racetrack_outage
description: Racetrack with GPS for the first 60 s, then a 300 s GPS outage (MAN and INS alone start from the GPS/INS solution)
duration_s: 360
initial: {h_agl_m: 100, airspeed_mps: 25, heading_deg: 180}
autopilot: {airspeed_mps: 25, h_agl_m: 100, max_bank_deg: 35}
path:
  type: racetrack
  heading_deg: 180
  length_m: 600
  radius_m: 150
  direction: cw
wind:
  enabled: false
  steady: {speed_mps: 4.0, from_deg: 200}
  turbulence: {enabled: true, intensity: moderate}
  shear: {enabled: true, phase: other}
  gusts:
    - {start_s: 120, amplitude_mps: [0.0, 0.0, 3.0], length_m: [60, 60, 60]}
gps:
  outage_start_s: 60
