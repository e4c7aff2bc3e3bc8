<?xml version="1.0" encoding="UTF-8"?>
<!-- fivearm: ring radius 25.0 m, 5 arms of 80.0 m; ring drawn counter-clockwise (right-hand traffic) -->
<nodes>
    <node id="r0" x="512024.62" y="5404004.34" type="priority"/>
    <node id="a0" x="512103.40" y="5404018.23" type="dead_end"/>
    <node id="r1" x="512004.34" y="5404024.62" type="priority"/>
    <node id="a1" x="512018.23" y="5404103.40" type="dead_end"/>
    <node id="r2" x="511978.35" y="5404012.50" type="priority"/>
    <node id="a2" x="511909.07" y="5404052.50" type="dead_end"/>
    <node id="r3" x="511980.85" y="5403983.93" type="priority"/>
    <node id="a3" x="511919.57" y="5403932.51" type="dead_end"/>
    <node id="r4" x="512008.55" y="5403976.51" type="priority"/>
    <node id="a4" x="512035.91" y="5403901.33" type="dead_end"/>
</nodes>
