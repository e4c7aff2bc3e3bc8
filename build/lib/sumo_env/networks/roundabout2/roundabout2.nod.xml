<?xml version="1.0" encoding="UTF-8"?>
<!-- roundabout2: ring radius 28.0 m, 4 arms of 100.0 m; ring drawn counter-clockwise (right-hand traffic) -->
<nodes>
    <node id="r0" x="28.00" y="0.00" type="priority"/>
    <node id="a0" x="128.00" y="0.00" type="dead_end"/>
    <node id="r1" x="0.00" y="28.00" type="priority"/>
    <node id="a1" x="0.00" y="128.00" type="dead_end"/>
    <node id="r2" x="-28.00" y="0.00" type="priority"/>
    <node id="a2" x="-128.00" y="0.00" type="dead_end"/>
    <node id="r3" x="-0.00" y="-28.00" type="priority"/>
    <node id="a3" x="-0.00" y="-128.00" type="dead_end"/>
</nodes>
