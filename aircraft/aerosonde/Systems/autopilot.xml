<?xml version="1.0"?>
<!--
  man-sim inner-loop autopilot for the Aerosonde, run by JSBSim at the simulation rate.
  Guidance (waypoints, racetrack, orbit, pilot-command script) runs in Python
  (man_sim/flight/autopilot.py) at a lower rate and only writes the set-points below.
  Loop structure after Beard & McLain (2012) ch. 6 (successive loop closure):
    roll hold:      da = kp_phi (phi_c - phi) - kd_phi p
    pitch hold:     de = kp_th (theta_c - theta) - kd_th q            (kp, kd < 0: TE-down = nose down)
    altitude hold:  theta_c = theta_trim + kp_h e_h + ki_h int(e_h) - kd_h hdot,  |theta_c - trim| < 15 deg
    airspeed hold:  dt = kp_V e_V + ki_V int(e_V)   (added to the trim throttle)
    yaw damper:     dr = kr (r - g/V sin(phi) cos(theta))               (coordinated-turn rate)
  Outputs are normalised commands (surface / 25 deg) summed in the FCS with trim and script offsets.
  Set-points (SI, written by Python): ap/enabled, ap/roll-cmd-rad, ap/h-agl-cmd-m, ap/vt-cmd-mps,
  ap/theta-trim-rad, and ap/terrain-elevation-ft: the terrain elevation JSBSim was given
  (ic/terrain-elevation-ft, ft), from which the altitude hold forms h AGL (left at 0 the hold
  would fly a height above the ellipsoid and dive into higher ground).
-->
<system name="autopilot">
  <property value="0">ap/enabled</property>
  <property value="0">ap/roll-cmd-rad</property>
  <property value="100">ap/h-agl-cmd-m</property>
  <property value="25">ap/vt-cmd-mps</property>
  <property value="0">ap/theta-trim-rad</property>
  <property value="0">ap/terrain-elevation-ft</property>
  <property value="1">ap/alt-hold</property>
  <property value="0">ap/pitch-cmd-rad</property>

  <channel name="ap-roll">
    <!-- da = kp_phi (phi_c - phi) - kd_phi p, one function (no intermediate properties:
         each FCS component costs a property write per frame) -->
    <fcs_function name="ap/aileron-cmd-norm">
      <function>
        <product>
          <property>ap/enabled</property>
          <difference>
            <product><value>0.6</value><difference><property>ap/roll-cmd-rad</property><property>attitude/phi-rad</property></difference></product>
            <product><value>0.05</value><property>velocities/p-rad_sec</property></product>
          </difference>
          <value>2.291831181</value>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="ap-altitude">
    <fcs_function name="ap/h-error-m">
      <!-- h AGL = geodetic altitude - terrain elevation: what position/h-agl-ft returns (bit for
           bit), without the ground-callback query that property costs every frame -->
      <function><difference><property>ap/h-agl-cmd-m</property><product><difference><property>position/geod-alt-ft</property><property>ap/terrain-elevation-ft</property></difference><value>0.3048</value></product></difference></function>
      <clipto> <min> -30 </min> <max> 30 </max> </clipto>
    </fcs_function>
    <pid name="ap/h-pid">
      <input>ap/h-error-m</input>
      <kp> 0.02 </kp>
      <ki> 0.002 </ki>
      <kd> 0.0 </kd>
      <trigger>ap/h-windup</trigger>
      <clipto> <min> -0.26 </min> <max> 0.26 </max> </clipto>
    </pid>
    <fcs_function name="ap/h-windup">
      <function><difference><value>1</value><property>ap/enabled</property></difference></function>
    </fcs_function>
    <fcs_function name="ap/pitch-cmd-total-rad">
      <function>
        <sum>
          <property>ap/theta-trim-rad</property>
          <property>ap/pitch-cmd-rad</property>
          <product>
            <property>ap/alt-hold</property>
            <difference>
              <property>ap/h-pid</property>
              <product><value>0.03</value><property>velocities/h-dot-fps</property><value>0.3048</value></product>
            </difference>
          </product>
        </sum>
      </function>
      <clipto> <min> -0.35 </min> <max> 0.35 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="ap-pitch">
    <!-- de = kp_th (theta_c - theta) - kd_th q, one function -->
    <fcs_function name="ap/elevator-cmd-norm">
      <function>
        <product>
          <property>ap/enabled</property>
          <sum>
            <product><value>-1.0</value><difference><property>ap/pitch-cmd-total-rad</property><property>attitude/theta-rad</property></difference></product>
            <product><value>0.42</value><property>velocities/q-rad_sec</property></product>
          </sum>
          <value>2.291831181</value>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="ap-airspeed">
    <fcs_function name="ap/vt-error-mps">
      <function><difference><property>ap/vt-cmd-mps</property><product><property>velocities/vt-fps</property><value>0.3048</value></product></difference></function>
      <clipto> <min> -10 </min> <max> 10 </max> </clipto>
    </fcs_function>
    <pid name="ap/vt-pid">
      <input>ap/vt-error-mps</input>
      <kp> 0.05 </kp>
      <ki> 0.01 </ki>
      <kd> 0.0 </kd>
      <trigger>ap/h-windup</trigger>
      <clipto> <min> -0.5 </min> <max> 0.6 </max> </clipto>
    </pid>
    <fcs_function name="ap/throttle-cmd-norm">
      <function><product><property>ap/enabled</property><property>ap/vt-pid</property></product></function>
    </fcs_function>
  </channel>

  <channel name="ap-yaw">
    <fcs_function name="ap/rudder-cmd-norm">
      <function>
        <product>
          <property>ap/enabled</property>
          <value>2.291831181</value>
          <value>0.3</value>
          <difference>
            <property>velocities/r-rad_sec</property>
            <quotient>
              <product><value>32.174</value><sin><property>attitude/phi-rad</property></sin><cos><property>attitude/theta-rad</property></cos></product>
              <max><property>velocities/vt-fps</property><value>30</value></max>
            </quotient>
          </difference>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
  </channel>
</system>
