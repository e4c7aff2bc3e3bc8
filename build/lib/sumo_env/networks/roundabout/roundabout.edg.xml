<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="in0" from="a0" to="r0" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out0" from="r0" to="a0" numLanes="1" speed="13.89" priority="1"/>
    <edge id="in1" from="a1" to="r1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out1" from="r1" to="a1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="in2" from="a2" to="r2" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out2" from="r2" to="a2" numLanes="1" speed="13.89" priority="1"/>
    <edge id="in3" from="a3" to="r3" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out3" from="r3" to="a3" numLanes="1" speed="13.89" priority="1"/>
    <edge id="ring0" from="r0" to="r1" numLanes="1" speed="8.33" priority="2" shape="20.00,0.00 19.70,3.47 18.79,6.84 17.32,10.00 15.32,12.86 12.86,15.32 10.00,17.32 6.84,18.79 3.47,19.70 0.00,20.00"/>
    <edge id="ring1" from="r1" to="r2" numLanes="1" speed="8.33" priority="2" shape="0.00,20.00 -3.47,19.70 -6.84,18.79 -10.00,17.32 -12.86,15.32 -15.32,12.86 -17.32,10.00 -18.79,6.84 -19.70,3.47 -20.00,0.00"/>
    <edge id="ring2" from="r2" to="r3" numLanes="1" speed="8.33" priority="2" shape="-20.00,0.00 -19.70,-3.47 -18.79,-6.84 -17.32,-10.00 -15.32,-12.86 -12.86,-15.32 -10.00,-17.32 -6.84,-18.79 -3.47,-19.70 -0.00,-20.00"/>
    <edge id="ring3" from="r3" to="r0" numLanes="1" speed="8.33" priority="2" shape="-0.00,-20.00 3.47,-19.70 6.84,-18.79 10.00,-17.32 12.86,-15.32 15.32,-12.86 17.32,-10.00 18.79,-6.84 19.70,-3.47 20.00,-0.00"/>
    <roundabout nodes="r0 r1 r2 r3" edges="ring0 ring1 ring2 ring3"/>
</edges>
