<?xml version="1.0" encoding="UTF-8"?>
<!-- highway: a straight three-lane road of 1 km (two edges), 20 m/s, like highway-env's highway -->
<nodes>
    <node id="start" x="0.00" y="0.00" type="priority"/>
    <node id="mid" x="500.00" y="0.00" type="priority"/>
    <node id="end" x="1000.00" y="0.00" type="priority"/>
</nodes>
