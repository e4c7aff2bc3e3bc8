<?xml version="1.0" encoding="UTF-8"?>
<!-- the ramp feeds the acceleration lane (merge_0), which ends at c: a car on it must change left -->
<connections>
    <connection from="main0" to="merge" fromLane="0" toLane="1"/>
    <connection from="main0" to="merge" fromLane="1" toLane="2"/>
    <connection from="ramp" to="merge" fromLane="0" toLane="0"/>
    <connection from="merge" to="main1" fromLane="1" toLane="0"/>
    <connection from="merge" to="main1" fromLane="2" toLane="1"/>
</connections>
