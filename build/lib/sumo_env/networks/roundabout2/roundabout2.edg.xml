<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="in0" from="a0" to="r0" numLanes="2" speed="13.89" priority="1"/>
    <edge id="out0" from="r0" to="a0" numLanes="2" speed="13.89" priority="1"/>
    <edge id="in1" from="a1" to="r1" numLanes="2" speed="13.89" priority="1"/>
    <edge id="out1" from="r1" to="a1" numLanes="2" speed="13.89" priority="1"/>
    <edge id="in2" from="a2" to="r2" numLanes="2" speed="13.89" priority="1"/>
    <edge id="out2" from="r2" to="a2" numLanes="2" speed="13.89" priority="1"/>
    <edge id="in3" from="a3" to="r3" numLanes="2" speed="13.89" priority="1"/>
    <edge id="out3" from="r3" to="a3" numLanes="2" speed="13.89" priority="1"/>
    <edge id="ring0" from="r0" to="r1" numLanes="2" speed="8.33" priority="2" shape="28.00,0.00 27.57,4.86 26.31,9.58 24.25,14.00 21.45,18.00 18.00,21.45 14.00,24.25 9.58,26.31 4.86,27.57 0.00,28.00"/>
    <edge id="ring1" from="r1" to="r2" numLanes="2" speed="8.33" priority="2" shape="0.00,28.00 -4.86,27.57 -9.58,26.31 -14.00,24.25 -18.00,21.45 -21.45,18.00 -24.25,14.00 -26.31,9.58 -27.57,4.86 -28.00,0.00"/>
    <edge id="ring2" from="r2" to="r3" numLanes="2" speed="8.33" priority="2" shape="-28.00,0.00 -27.57,-4.86 -26.31,-9.58 -24.25,-14.00 -21.45,-18.00 -18.00,-21.45 -14.00,-24.25 -9.58,-26.31 -4.86,-27.57 -0.00,-28.00"/>
    <edge id="ring3" from="r3" to="r0" numLanes="2" speed="8.33" priority="2" shape="-0.00,-28.00 4.86,-27.57 9.58,-26.31 14.00,-24.25 18.00,-21.45 21.45,-18.00 24.25,-14.00 26.31,-9.58 27.57,-4.86 28.00,-0.00"/>
    <roundabout nodes="r0 r1 r2 r3" edges="ring0 ring1 ring2 ring3"/>
</edges>
