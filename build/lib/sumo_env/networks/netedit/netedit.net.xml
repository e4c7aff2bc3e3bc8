<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12T12:03:26.756909+00:00 by Eclipse SUMO netedit 1.28.0
<neteditConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/neteditConfiguration.xsd">

    <input>
        <sumo-net-file value="/tmp/ne2/netedit.net.xml"/>
        <node-files value="design.nod.xml"/>
        <edge-files value="design.edg.xml"/>
    </input>

    <output>
        <output-file value="/tmp/ne2/netedit.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <building_defaults>
        <default.lanewidth value="3.5"/>
    </building_defaults>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.internal-link-detail value="10"/>
    </junctions>

    <visualisation>
        <window-size value="1000,800"/>
        <window-pos value="0,0"/>
    </visualisation>

</neteditConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" junctionLinkDetail="10" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-129.99,-101.61,110.30,91.65" origBoundary="-129.99,-101.61,110.30,91.65" projParameter="!"/>

    <edge id=":j0_0" function="internal">
        <lane id=":j0_0_0" index="0" speed="7.17" length="8.75" width="3.50" shape="28.10,6.73 27.09,6.62 26.14,6.64 25.25,6.81 24.41,7.11 23.63,7.55 22.91,8.13 22.25,8.85 21.65,9.71 21.10,10.70"/>
    </edge>
    <edge id=":j0_1" function="internal">
        <lane id=":j0_1_0" index="0" speed="7.16" length="8.75" width="3.50" shape="23.49,-2.85 23.66,-1.72 23.93,-0.71 24.31,0.19 24.78,0.98 25.36,1.67 26.05,2.24 26.83,2.70 27.72,3.05 28.71,3.28"/>
    </edge>
    <edge id=":j0_2" function="internal">
        <lane id=":j0_2_0" index="0" speed="8.33" length="13.95" width="3.50" shape="23.49,-2.85 23.61,-1.22 23.64,0.35 23.58,1.88 23.42,3.37 23.16,4.84 22.80,6.30 22.34,7.75 21.77,9.22 21.10,10.70"/>
    </edge>
    <edge id=":j1_0" function="internal">
        <lane id=":j1_0_0" index="0" speed="7.17" length="8.73" width="3.50" shape="4.87,23.15 3.77,23.42 2.78,23.78 1.92,24.23 1.17,24.78 0.55,25.41 0.04,26.14 -0.35,26.96 -0.62,27.87 -0.77,28.87"/>
    </edge>
    <edge id=":j1_1" function="internal">
        <lane id=":j1_1_0" index="0" speed="8.33" length="13.94" width="3.50" shape="4.87,23.15 3.26,23.42 1.70,23.59 0.18,23.65 -1.32,23.62 -2.80,23.49 -4.29,23.26 -5.77,22.93 -7.28,22.49 -8.82,21.95"/>
    </edge>
    <edge id=":j1_2" function="internal">
        <lane id=":j1_2_0" index="0" speed="7.17" length="8.73" width="3.50" shape="-4.26,28.57 -4.23,27.55 -4.34,26.61 -4.58,25.73 -4.96,24.93 -5.46,24.19 -6.10,23.53 -6.88,22.93 -7.78,22.41 -8.82,21.95"/>
    </edge>
    <edge id=":j2_0" function="internal">
        <lane id=":j2_0_0" index="0" speed="7.18" length="8.74" width="3.50" shape="-28.10,-6.73 -27.09,-6.62 -26.14,-6.64 -25.25,-6.81 -24.42,-7.11 -23.64,-7.55 -22.92,-8.13 -22.25,-8.85 -21.65,-9.70 -21.10,-10.70"/>
    </edge>
    <edge id=":j2_1" function="internal">
        <lane id=":j2_1_0" index="0" speed="7.17" length="8.74" width="3.50" shape="-23.49,2.84 -23.66,1.72 -23.94,0.71 -24.31,-0.19 -24.79,-0.99 -25.37,-1.67 -26.05,-2.24 -26.83,-2.70 -27.72,-3.04 -28.70,-3.28"/>
    </edge>
    <edge id=":j2_2" function="internal">
        <lane id=":j2_2_0" index="0" speed="8.33" length="13.95" width="3.50" shape="-23.49,2.84 -23.61,1.22 -23.65,-0.35 -23.58,-1.88 -23.43,-3.37 -23.17,-4.84 -22.81,-6.30 -22.35,-7.75 -21.78,-9.22 -21.10,-10.70"/>
    </edge>
    <edge id=":j3_0" function="internal">
        <lane id=":j3_0_0" index="0" speed="7.17" length="8.75" width="3.50" shape="-0.77,-28.88 -0.62,-27.88 -0.35,-26.97 0.04,-26.14 0.55,-25.41 1.18,-24.78 1.92,-24.23 2.79,-23.78 3.78,-23.42 4.88,-23.16"/>
    </edge>
    <edge id=":j3_1" function="internal">
        <lane id=":j3_1_0" index="0" speed="7.18" length="8.74" width="3.50" shape="-8.83,-21.95 -7.79,-22.41 -6.88,-22.94 -6.11,-23.54 -5.47,-24.21 -4.96,-24.95 -4.58,-25.75 -4.34,-26.63 -4.23,-27.57 -4.26,-28.58"/>
    </edge>
    <edge id=":j3_2" function="internal">
        <lane id=":j3_2_0" index="0" speed="8.33" length="13.96" width="3.50" shape="-8.83,-21.95 -7.29,-22.50 -5.78,-22.94 -4.29,-23.27 -2.81,-23.50 -1.32,-23.63 0.18,-23.66 1.71,-23.59 3.27,-23.42 4.88,-23.16"/>
    </edge>

    <edge id="a0in" from="t0" to="j0" priority="1">
        <lane id="a0in_0" index="0" speed="13.89" length="83.16" width="3.50" shape="110.00,21.17 28.10,6.73"/>
    </edge>
    <edge id="a0out" from="j0" to="t0" priority="1">
        <lane id="a0out_0" index="0" speed="13.89" length="83.16" width="3.50" shape="28.71,3.28 110.60,17.73"/>
    </edge>
    <edge id="a1in" from="t1" to="j1" priority="1">
        <lane id="a1in_0" index="0" speed="11.11" length="63.17" width="3.50" shape="-9.76,91.50 -4.26,28.57"/>
    </edge>
    <edge id="a1out" from="j1" to="t1" priority="1">
        <lane id="a1out_0" index="0" speed="11.11" length="63.17" width="3.50" shape="-0.77,28.87 -6.28,91.80"/>
    </edge>
    <edge id="a2in" from="t2" to="j2" priority="1">
        <lane id="a2in_0" index="0" speed="13.89" length="103.16" width="3.50" shape="-129.69,-24.64 -28.10,-6.73"/>
    </edge>
    <edge id="a2out" from="j2" to="t2" priority="1">
        <lane id="a2out_0" index="0" speed="13.89" length="103.16" width="3.50" shape="-28.70,-3.28 -130.29,-21.20"/>
    </edge>
    <edge id="a3in" from="t3" to="j3" priority="1">
        <lane id="a3in_0" index="0" speed="11.11" length="73.16" width="3.50" shape="-7.15,-101.76 -0.77,-28.88"/>
    </edge>
    <edge id="a3out" from="j3" to="t3" priority="1">
        <lane id="a3out_0" index="0" speed="11.11" length="73.16" width="3.50" shape="-4.26,-28.58 -10.63,-101.46"/>
    </edge>
    <edge id="c0" from="j0" to="j1" priority="2" shape="21.67,3.82 20.59,7.75 18.81,11.41 16.38,14.69 13.39,17.45 9.95,19.62 6.16,21.12 2.16,21.89 -1.92,21.92">
        <lane id="c0_0" index="0" speed="8.33" length="21.21" width="3.50" shape="21.10,10.70 20.31,12.32 17.69,15.86 14.46,18.84 10.75,21.19 6.65,22.81 4.87,23.15"/>
    </edge>
    <edge id="c1" from="j1" to="j2" priority="2" shape="-1.92,21.92 -5.90,21.19 -9.68,19.75 -13.14,17.65 -16.15,14.94 -18.61,11.73 -20.45,8.12 -21.59,4.24 -22.00,0.21 -21.67,-3.82">
        <lane id="c1_0" index="0" speed="8.33" length="25.35" width="3.50" shape="-8.82,21.95 -10.45,21.33 -14.19,19.06 -17.44,16.13 -20.10,12.67 -22.08,8.77 -23.31,4.58 -23.49,2.84"/>
    </edge>
    <edge id="c2" from="j2" to="j3" priority="2" shape="-21.67,-3.82 -20.58,-7.78 -18.77,-11.47 -16.31,-14.76 -13.28,-17.54 -9.79,-19.70 -5.96,-21.18 -1.92,-21.92">
        <lane id="c2_0" index="0" speed="8.33" length="17.06" width="3.50" shape="-21.10,-10.70 -20.27,-12.39 -17.61,-15.94 -14.34,-18.94 -10.57,-21.27 -8.83,-21.95"/>
    </edge>
    <edge id="c3" from="j3" to="j0" priority="2" shape="-1.92,-21.92 2.11,-21.90 6.06,-21.15 9.82,-19.69 13.24,-17.57 16.22,-14.86 18.66,-11.66 20.47,-8.06 21.60,-4.20 22.00,-0.19 21.67,3.82">
        <lane id="c3_0" index="0" speed="8.33" length="29.48" width="3.50" shape="4.88,-23.16 6.54,-22.84 10.60,-21.26 14.30,-18.97 17.52,-16.05 20.15,-12.59 22.10,-8.70 23.33,-4.54 23.49,-2.85"/>
    </edge>

    <junction id="j0" type="priority" x="21.67" y="3.82" incLanes="a0in_0 c3_0" intLanes=":j0_0_0 :j0_1_0 :j0_2_0" shape="27.80,8.45 29.01,1.56 27.09,0.82 26.39,0.20 25.85,-0.60 25.47,-1.57 25.27,-2.70 21.72,-2.99 21.98,-0.11 22.06,2.06 21.90,3.86 21.44,5.60 20.62,7.62 19.38,10.23 22.81,11.18 24.09,9.40 24.87,8.84 25.75,8.49 26.72,8.36">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="j1" type="priority" x="-1.92" y="21.92" incLanes="c0_0 a1in_0" intLanes=":j1_0_0 :j1_1_0 :j1_2_0" shape="4.89,24.93 4.85,21.37 2.02,21.89 -0.14,22.16 -1.94,22.16 -3.71,21.85 -5.79,21.20 -8.50,20.20 -9.14,23.70 -7.27,24.81 -6.64,25.53 -6.22,26.38 -6.01,27.34 -6.00,28.41 0.97,29.02 1.54,27.06 2.10,26.30 2.84,25.69 3.77,25.24">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="100" cont="0"/>
        <request index="2" response="010" foes="010" cont="0"/>
    </junction>
    <junction id="j2" type="priority" x="-21.67" y="-3.82" incLanes="a2in_0 c1_0" intLanes=":j2_0_0 :j2_1_0 :j2_2_0" shape="-19.38,-10.22 -22.81,-11.18 -24.09,-9.40 -24.87,-8.84 -25.75,-8.49 -26.72,-8.36 -27.79,-8.45 -29.01,-1.56 -27.09,-0.82 -26.39,-0.20 -25.85,0.60 -25.47,1.56 -25.26,2.70 -21.72,2.99 -21.99,0.11 -22.07,-2.07 -21.91,-3.86 -21.45,-5.61 -20.63,-7.62">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="j3" type="priority" x="-1.92" y="-21.92" incLanes="a3in_0 c2_0" intLanes=":j3_0_0 :j3_1_0 :j3_2_0" shape="4.87,-21.38 4.89,-24.93 2.85,-25.70 2.10,-26.30 1.54,-27.06 1.16,-27.97 0.97,-29.04 -6.00,-28.43 -6.22,-26.39 -6.64,-25.55 -7.27,-24.82 -8.11,-24.20 -9.15,-23.70 -8.50,-20.20 -5.80,-21.21 -3.72,-21.86 -1.94,-22.16 -0.14,-22.16 2.02,-21.89">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="t0" type="dead_end" x="110.30" y="19.45" incLanes="a0out_0" intLanes="" shape="110.30,19.45 110.91,16.00 110.30,19.45"/>
    <junction id="t1" type="dead_end" x="-8.02" y="91.65" incLanes="a1out_0" intLanes="" shape="-8.02,91.65 -4.53,91.96 -8.02,91.65"/>
    <junction id="t2" type="dead_end" x="-129.99" y="-22.92" incLanes="a2out_0" intLanes="" shape="-129.99,-22.92 -130.60,-19.47 -129.99,-22.92"/>
    <junction id="t3" type="dead_end" x="-8.89" y="-101.61" incLanes="a3out_0" intLanes="" shape="-8.89,-101.61 -12.38,-101.31 -8.89,-101.61"/>

    <connection from="a0in" to="c0" fromLane="0" toLane="0" via=":j0_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="a1in" to="c1" fromLane="0" toLane="0" via=":j1_2_0" dir="r" state="m" visibility="9.00"/>
    <connection from="a2in" to="c2" fromLane="0" toLane="0" via=":j2_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="a3in" to="c3" fromLane="0" toLane="0" via=":j3_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="c0" to="a1out" fromLane="0" toLane="0" via=":j1_0_0" dir="r" state="M"/>
    <connection from="c0" to="c1" fromLane="0" toLane="0" via=":j1_1_0" dir="s" state="M"/>
    <connection from="c1" to="a2out" fromLane="0" toLane="0" via=":j2_1_0" dir="r" state="M"/>
    <connection from="c1" to="c2" fromLane="0" toLane="0" via=":j2_2_0" dir="s" state="M"/>
    <connection from="c2" to="a3out" fromLane="0" toLane="0" via=":j3_1_0" dir="r" state="M"/>
    <connection from="c2" to="c3" fromLane="0" toLane="0" via=":j3_2_0" dir="s" state="M"/>
    <connection from="c3" to="a0out" fromLane="0" toLane="0" via=":j0_1_0" dir="r" state="M"/>
    <connection from="c3" to="c0" fromLane="0" toLane="0" via=":j0_2_0" dir="s" state="M"/>

    <connection from=":j0_0" to="c0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j0_1" to="a0out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j0_2" to="c0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":j1_0" to="a1out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j1_1" to="c1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":j1_2" to="c1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j2_0" to="c2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j2_1" to="a2out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j2_2" to="c2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":j3_0" to="c3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j3_1" to="a3out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":j3_2" to="c3" fromLane="0" toLane="0" dir="s" state="M"/>

    <roundabout nodes="j0 j1 j2 j3" edges="c0 c1 c2 c3"/>

</net>
