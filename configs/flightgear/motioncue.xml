<?xml version="1.0"?>
<!--
  motioncue's FlightGear protocol, version 1: what fgfs sends the bridge (motioncue-flightgear)
  once a frame. Binary, network byte order, 132 bytes: 13 doubles, 6 ints (0 or 1), then a footer
  of 0x4d43 ("MC") and the version (0x0001). The bridge refuses (and counts) a datagram of another
  length, magic or version; change the chunks only together with the version and the decoder
  (common/flightgear/src/protocol.cpp).

  Install: deploy/install-flightgear.sh puts it in $FG_ROOT/Protocol/. fgfs then sends it with
  its option generic=socket,out,120,BRIDGE-HOST,5510,udp,motioncue (two hyphens before it; an
  XML comment cannot hold them).

  Body axes: x forward, y right, z down. The accelerations are the specific force at the pilot's
  eye point (JSBSim includes the lever arm from the centre of gravity; YASim gives it at the
  centre of gravity): z is about -32.17 ft/s^2 at rest.
-->
<PropertyList>
  <generic>
    <output>
      <binary_mode>true</binary_mode>
      <byte_order>network</byte_order>
      <binary_footer>magic,0x4d430001</binary_footer>

      <chunk><name>sim time (s)</name><type>double</type><node>/sim/time/elapsed-sec</node></chunk>

      <chunk><name>pilot x accel (ft/s^2)</name><type>double</type><node>/accelerations/pilot/x-accel-fps_sec</node></chunk>
      <chunk><name>pilot y accel (ft/s^2)</name><type>double</type><node>/accelerations/pilot/y-accel-fps_sec</node></chunk>
      <chunk><name>pilot z accel (ft/s^2)</name><type>double</type><node>/accelerations/pilot/z-accel-fps_sec</node></chunk>

      <chunk><name>p (rad/s)</name><type>double</type><node>/orientation/p-body</node></chunk>
      <chunk><name>q (rad/s)</name><type>double</type><node>/orientation/q-body</node></chunk>
      <chunk><name>r (rad/s)</name><type>double</type><node>/orientation/r-body</node></chunk>

      <chunk><name>roll (deg)</name><type>double</type><node>/orientation/roll-deg</node></chunk>
      <chunk><name>pitch (deg)</name><type>double</type><node>/orientation/pitch-deg</node></chunk>
      <chunk><name>heading (deg)</name><type>double</type><node>/orientation/heading-deg</node></chunk>

      <chunk><name>airspeed (kt)</name><type>double</type><node>/velocities/airspeed-kt</node></chunk>
      <chunk><name>altitude above ground (ft)</name><type>double</type><node>/position/altitude-agl-ft</node></chunk>
      <chunk><name>turbulence (0 none .. 1 severe)</name><type>double</type><node>/environment/turbulence/magnitude-norm</node></chunk>

      <chunk><name>paused</name><type>int</type><node>/sim/freeze/master</node></chunk>
      <chunk><name>replay</name><type>int</type><node>/sim/replay/replay-state</node></chunk>
      <chunk><name>crashed</name><type>int</type><node>/sim/crashed</node></chunk>
      <chunk><name>nose or tail gear on the ground</name><type>int</type><node>/gear/gear[0]/wow</node></chunk>
      <chunk><name>left gear on the ground</name><type>int</type><node>/gear/gear[1]/wow</node></chunk>
      <chunk><name>right gear on the ground</name><type>int</type><node>/gear/gear[2]/wow</node></chunk>
    </output>
  </generic>
</PropertyList>
