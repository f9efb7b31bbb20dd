# A long return to launch through GPS denial: scenarios/rtl_denied.yaml (after ArduPilot's
# `Deadreckoning` autotest, Tools/autotest/arduplane.py) with the loiter and the GPS cut 3 km
# from home instead of 700 m, so that the aircraft flies home on its estimate for minutes.
# A clockwise 150 m orbit centred 3000 m north of home, 100 m AGL, 25 m/s, in a 10 m/s wind
# from the west at the loiter height with moderate turbulence; GPS for the first 120 s, then
# denied to the end; RTL at the cut and a 5 min loiter over home (an orbit of 150 m about the
# site origin). 600 s = 120 s + ~130-150 s home (2.7-3 km at ~23 m/s crosswind ground speed,
# plus the turns) + 300 s, rounded up.
# Wind: the steady speed is given at 20 ft AGL and sheared by the MIL-F-8785C log law
# (z0 = 2 ft: x2.215 at 100 m), so 4.515 m/s at 20 ft is the autotest's 10 m/s at 100 m.
name: rtl_long
description: Loiter 3 km from home in a 10 m/s west wind, GPS denied at 120 s, RTL and a 5 min loiter over home
duration_s: 600
initial: {north_m: 3000, east_m: -150, h_agl_m: 100, airspeed_mps: 25, heading_deg: 0}
autopilot: {airspeed_mps: 25, h_agl_m: 100, max_bank_deg: 35}
path: {type: orbit, center_north_m: 3000, center_east_m: 0, radius_m: 150, direction: cw}
pilot:
  - {t: 120, cmd: rtl, radius_m: 150}
wind:
  enabled: true
  steady: {speed_mps: 4.515, from_deg: 270}
  turbulence: {enabled: true, intensity: moderate}
  shear: {enabled: true, phase: other}
gps:
  outage_start_s: 120
# the guidance and the altitude hold fly on the run's own filter (man_sim.study.in_loop)
guidance: {source: nav}
