<?xml version="1.0" encoding="UTF-8"?>
<!-- highway-v0: a straight four-lane road of 600 m (two edges) at 30 m/s, like highway-env's highway-v0 -->
<nodes>
    <node id="start" x="0.00" y="0.00" type="priority"/>
    <node id="mid" x="300.00" y="0.00" type="priority"/>
    <node id="end" x="600.00" y="0.00" type="priority"/>
</nodes>
