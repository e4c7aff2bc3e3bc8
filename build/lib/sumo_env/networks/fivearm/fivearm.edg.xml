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
    <edge id="in4" from="a4" to="r4" numLanes="1" speed="13.89" priority="1"/>
    <edge id="out4" from="r4" to="a4" numLanes="1" speed="13.89" priority="1"/>
    <edge id="ring0" from="r0" to="r1" numLanes="2" speed="8.33" priority="2" shape="512024.62,5404004.34 512023.49,5404008.55 512021.65,5404012.50 512019.15,5404016.07 512016.07,5404019.15 512012.50,5404021.65 512008.55,5404023.49 512004.34,5404024.62"/>
    <edge id="ring1" from="r1" to="r2" numLanes="2" speed="8.33" priority="2" shape="512004.34,5404024.62 512000.00,5404025.00 511995.66,5404024.62 511991.45,5404023.49 511987.50,5404021.65 511983.93,5404019.15 511980.85,5404016.07 511978.35,5404012.50"/>
    <edge id="ring2" from="r2" to="r3" numLanes="2" speed="8.33" priority="2" shape="511978.35,5404012.50 511976.51,5404008.55 511975.38,5404004.34 511975.00,5404000.00 511975.38,5403995.66 511976.51,5403991.45 511978.35,5403987.50 511980.85,5403983.93"/>
    <edge id="ring3" from="r3" to="r4" numLanes="2" speed="8.33" priority="2" shape="511980.85,5403983.93 511983.93,5403980.85 511987.50,5403978.35 511991.45,5403976.51 511995.66,5403975.38 512000.00,5403975.00 512004.34,5403975.38 512008.55,5403976.51"/>
    <edge id="ring4" from="r4" to="r0" numLanes="2" speed="8.33" priority="2" shape="512008.55,5403976.51 512012.50,5403978.35 512016.07,5403980.85 512019.15,5403983.93 512021.65,5403987.50 512023.49,5403991.45 512024.62,5403995.66 512025.00,5404000.00 512024.62,5404004.34"/>
    <roundabout nodes="r0 r1 r2 r3 r4" edges="ring0 ring1 ring2 ring3 ring4"/>
</edges>
