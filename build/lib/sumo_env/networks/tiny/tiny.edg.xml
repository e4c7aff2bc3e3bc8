<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="in0" from="a0" to="r0" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out0" from="r0" to="a0" numLanes="1" speed="13.89" priority="1"/>
    <edge id="in1" from="a1" to="r1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out1" from="r1" to="a1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="in2" from="a2" to="r2" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out2" from="r2" to="a2" numLanes="1" speed="13.89" priority="1"/>
    <edge id="ring0" from="r0" to="r1" numLanes="1" speed="8.33" priority="2" shape="15.00,0.00 14.77,2.60 14.10,5.13 12.99,7.50 11.49,9.64 9.64,11.49 7.50,12.99 5.13,14.10 2.60,14.77 0.00,15.00 -2.60,14.77 -5.13,14.10 -7.50,12.99"/>
    <edge id="ring1" from="r1" to="r2" numLanes="1" speed="8.33" priority="2" shape="-7.50,12.99 -9.64,11.49 -11.49,9.64 -12.99,7.50 -14.10,5.13 -14.77,2.60 -15.00,0.00 -14.77,-2.60 -14.10,-5.13 -12.99,-7.50 -11.49,-9.64 -9.64,-11.49 -7.50,-12.99"/>
    <edge id="ring2" from="r2" to="r0" numLanes="1" speed="8.33" priority="2" shape="-7.50,-12.99 -5.13,-14.10 -2.60,-14.77 -0.00,-15.00 2.60,-14.77 5.13,-14.10 7.50,-12.99 9.64,-11.49 11.49,-9.64 12.99,-7.50 14.10,-5.13 14.77,-2.60 15.00,-0.00"/>
    <roundabout nodes="r0 r1 r2" edges="ring0 ring1 ring2"/>
</edges>
