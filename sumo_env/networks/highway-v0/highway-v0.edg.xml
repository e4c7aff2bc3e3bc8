<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="road0" from="start" to="mid" numLanes="4" speed="30.00"/>
    <edge id="road1" from="mid" to="end" numLanes="4" speed="30.00"/>
</edges>
