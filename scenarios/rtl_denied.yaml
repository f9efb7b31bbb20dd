# Return to launch through GPS denial, after ArduPilot's `Deadreckoning` autotest
# (Tools/autotest/arduplane.py, `deadreckoning_main`): wind from the west at 10 m/s; the plane
# loiters about 700 m from home at 100 m ("stewing" while the EKF learns the wind), GPS is
# disabled (SIM_GPS_DISABLE = 1), it flies RTL and must come within 100-200 m of home, and the
# position estimate may never diverge from the simulator's true position by more than 200 m.
# Here: a clockwise 150 m orbit centred 700 m north of home (the autotest's 500 m N, 500 m E),
# 100 m AGL, 25 m/s; GPS for the first 120 s (the filters calibrate and learn the wind), then
# denied to the end; RTL at the cut (the autotest waits 20 s more in the loiter first) and a
# 5 min loiter over home (an orbit of 150 m about the site origin), which the mission metrics
# (man_sim.study.mission.rtl_metrics) read. 460 s = 120 s + ~40 s home (550 m at ~23 m/s
# crosswind ground speed, plus the turn) + 300 s.
# Wind: the steady speed is given at 20 ft AGL and sheared by the MIL-F-8785C log law
# (z0 = 2 ft: x2.215 at 100 m), so 4.515 m/s at 20 ft is the autotest's 10 m/s at the loiter
# height (SITL's wind is full strength above SIM_WIND_T_ALT, 60 m); moderate Dryden turbulence.
name: rtl_denied
description: Loiter 700 m from home in a 10 m/s west wind, GPS denied at 120 s, RTL and a 5 min loiter over home
duration_s: 460
initial: {north_m: 700, east_m: -150, h_agl_m: 100, airspeed_mps: 25, heading_deg: 0}
autopilot: {airspeed_mps: 25, h_agl_m: 100, max_bank_deg: 35}
path: {type: orbit, center_north_m: 700, center_east_m: 0, radius_m: 150, direction: cw}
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
