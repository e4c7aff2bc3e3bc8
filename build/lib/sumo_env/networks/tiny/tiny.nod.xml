<?xml version="1.0" encoding="UTF-8"?>
<!-- tiny: ring radius 15.0 m, 3 arms of 40.0 m; ring drawn counter-clockwise (right-hand traffic) -->
<nodes>
    <node id="r0" x="15.00" y="0.00" type="priority"/>
    <node id="a0" x="55.00" y="0.00" type="dead_end"/>
    <node id="r1" x="-7.50" y="12.99" type="priority"/>
    <node id="a1" x="-27.50" y="47.63" type="dead_end"/>
    <node id="r2" x="-7.50" y="-12.99" type="priority"/>
    <node id="a2" x="-27.50" y="-47.63" type="dead_end"/>
</nodes>
