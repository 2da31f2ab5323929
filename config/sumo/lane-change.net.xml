<?xml version="1.0" encoding="UTF-8"?>

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,12.95,2000.00,12.95" origBoundary="0.00,12.95,2000.00,12.95" projParameter="!"/>

    <edge id="road" from="up" to="down_end" priority="1">
        <lane id="road_0" index="0" speed="29.17" length="2000.00" width="3.70" shape="0.00,3.70 2000.00,3.70"/>
        <lane id="road_1" index="1" speed="29.17" length="2000.00" width="3.70" shape="0.00,7.40 2000.00,7.40"/>
        <lane id="road_2" index="2" speed="29.17" length="2000.00" width="3.70" shape="0.00,11.10 2000.00,11.10"/>
    </edge>

    <junction id="down_end" type="dead_end" x="2000.00" y="12.95" incLanes="road_0 road_1 road_2" intLanes="" shape="2000.00,1.85 2000.00,12.95"/>
    <junction id="up" type="dead_end" x="0.00" y="12.95" incLanes="" intLanes="" shape="0.00,12.95 0.00,1.85"/>

</net>
