<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="main0" from="a" to="b" numLanes="2" speed="20.00" priority="2"/>
    <edge id="ramp" from="r" to="b" numLanes="1" speed="15.00" priority="1"/>
    <edge id="merge" from="b" to="c" numLanes="3" speed="20.00" priority="2"/>
    <edge id="main1" from="c" to="d" numLanes="2" speed="20.00" priority="2"/>
</edges>
