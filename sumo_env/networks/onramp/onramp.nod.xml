<?xml version="1.0" encoding="UTF-8"?>
<!-- onramp: a two-lane main road joined by an on-ramp whose acceleration lane ends after 150 m -->
<nodes>
    <node id="a" x="0.00" y="0.00" type="priority"/>
    <node id="b" x="300.00" y="0.00" type="priority"/>
    <node id="c" x="450.00" y="0.00" type="priority"/>
    <node id="d" x="750.00" y="0.00" type="priority"/>
    <node id="r" x="50.00" y="-60.00" type="priority"/>
</nodes>
