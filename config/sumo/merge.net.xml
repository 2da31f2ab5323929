<?xml version="1.0" encoding="UTF-8"?>

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,12.95,1400.00,12.95" origBoundary="0.00,12.95,1400.00,12.95" projParameter="!"/>

    <edge id=":merge_end_0" function="internal">
        <lane id=":merge_end_0_0" index="0" speed="29.17" length="1.00" width="3.70" shape="724.50,3.70 725.50,3.70"/>
        <lane id=":merge_end_0_1" index="1" speed="29.17" length="1.00" width="3.70" shape="724.50,7.40 725.50,7.40"/>
        <lane id=":merge_end_0_2" index="2" speed="29.17" length="1.00" width="3.70" shape="724.50,11.10 725.50,11.10"/>
    </edge>
    <edge id=":merge_start_0" function="internal">
        <lane id=":merge_start_0_0" index="0" speed="29.17" length="0.10" width="3.70" shape="600.00,-0.00 600.00,-0.00"/>
        <lane id=":merge_start_0_1" index="1" speed="29.17" length="0.10" width="3.70" shape="600.00,3.70 600.00,3.70"/>
        <lane id=":merge_start_0_2" index="2" speed="29.17" length="0.10" width="3.70" shape="600.00,7.40 600.00,7.40"/>
        <lane id=":merge_start_0_3" index="3" speed="29.17" length="0.10" width="3.70" shape="600.00,11.10 600.00,11.10"/>
    </edge>
    <edge id=":ramp_start_0" function="internal">
        <lane id=":ramp_start_0_0" index="0" speed="29.17" length="1.00" width="3.70" shape="449.50,3.70 450.50,3.70"/>
        <lane id=":ramp_start_0_1" index="1" speed="29.17" length="1.00" width="3.70" shape="449.50,7.40 450.50,7.40"/>
        <lane id=":ramp_start_0_2" index="2" speed="29.17" length="1.00" width="3.70" shape="449.50,11.10 450.50,11.10"/>
    </edge>

    <edge id="down" from="merge_end" to="down_end" priority="1">
        <lane id="down_0" index="0" speed="29.17" length="674.50" width="3.70" shape="725.50,3.70 1400.00,3.70"/>
        <lane id="down_1" index="1" speed="29.17" length="674.50" width="3.70" shape="725.50,7.40 1400.00,7.40"/>
        <lane id="down_2" index="2" speed="29.17" length="674.50" width="3.70" shape="725.50,11.10 1400.00,11.10"/>
    </edge>
    <edge id="fwy_a" from="up" to="ramp_start" priority="1">
        <lane id="fwy_a_0" index="0" speed="29.17" length="449.50" width="3.70" shape="0.00,3.70 449.50,3.70"/>
        <lane id="fwy_a_1" index="1" speed="29.17" length="449.50" width="3.70" shape="0.00,7.40 449.50,7.40"/>
        <lane id="fwy_a_2" index="2" speed="29.17" length="449.50" width="3.70" shape="0.00,11.10 449.50,11.10"/>
    </edge>
    <edge id="fwy_b" from="ramp_start" to="merge_start" priority="1">
        <lane id="fwy_b_0" index="0" speed="29.17" length="149.50" width="3.70" shape="450.50,-0.00 600.00,-0.00" changeLeft="emergency"/>
        <lane id="fwy_b_1" index="1" speed="29.17" length="149.50" width="3.70" shape="450.50,3.70 600.00,3.70" changeRight="emergency"/>
        <lane id="fwy_b_2" index="2" speed="29.17" length="149.50" width="3.70" shape="450.50,7.40 600.00,7.40"/>
        <lane id="fwy_b_3" index="3" speed="29.17" length="149.50" width="3.70" shape="450.50,11.10 600.00,11.10"/>
    </edge>
    <edge id="merge" from="merge_start" to="merge_end" priority="1">
        <lane id="merge_0" index="0" speed="29.17" length="124.50" width="3.70" shape="600.00,-0.00 724.50,-0.00"/>
        <lane id="merge_1" index="1" speed="29.17" length="124.50" width="3.70" shape="600.00,3.70 724.50,3.70" changeRight="emergency"/>
        <lane id="merge_2" index="2" speed="29.17" length="124.50" width="3.70" shape="600.00,7.40 724.50,7.40"/>
        <lane id="merge_3" index="3" speed="29.17" length="124.50" width="3.70" shape="600.00,11.10 724.50,11.10"/>
    </edge>

    <junction id="down_end" type="dead_end" x="1400.00" y="12.95" incLanes="down_0 down_1 down_2" intLanes="" shape="1400.00,1.85 1400.00,12.95"/>
    <junction id="merge_end" type="priority" x="725.00" y="12.95" incLanes="merge_0 merge_1 merge_2 merge_3" intLanes=":merge_end_0_0 :merge_end_0_1 :merge_end_0_2" shape="725.50,12.95 725.50,1.85 724.50,-1.85 724.50,12.95" radius="0.50">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="merge_start" type="priority" x="600.00" y="12.95" incLanes="fwy_b_0 fwy_b_1 fwy_b_2 fwy_b_3" intLanes=":merge_start_0_0 :merge_start_0_1 :merge_start_0_2 :merge_start_0_3" shape="600.00,12.95 600.00,-1.85 600.00,12.95" radius="0.50">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="ramp_start" type="priority" x="450.00" y="12.95" incLanes="fwy_a_0 fwy_a_1 fwy_a_2" intLanes=":ramp_start_0_0 :ramp_start_0_1 :ramp_start_0_2" shape="450.50,12.95 450.50,-1.85 449.50,1.85 449.50,12.95" radius="0.50">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="up" type="dead_end" x="0.00" y="12.95" incLanes="" intLanes="" shape="0.00,12.95 0.00,1.85"/>

    <connection from="fwy_a" to="fwy_b" fromLane="0" toLane="1" via=":ramp_start_0_0" dir="s" state="M"/>
    <connection from="fwy_a" to="fwy_b" fromLane="1" toLane="2" via=":ramp_start_0_1" dir="s" state="M"/>
    <connection from="fwy_a" to="fwy_b" fromLane="2" toLane="3" via=":ramp_start_0_2" dir="s" state="M"/>
    <connection from="fwy_b" to="merge" fromLane="0" toLane="0" via=":merge_start_0_0" dir="s" state="M"/>
    <connection from="fwy_b" to="merge" fromLane="1" toLane="1" via=":merge_start_0_1" dir="s" state="M"/>
    <connection from="fwy_b" to="merge" fromLane="2" toLane="2" via=":merge_start_0_2" dir="s" state="M"/>
    <connection from="fwy_b" to="merge" fromLane="3" toLane="3" via=":merge_start_0_3" dir="s" state="M"/>
    <connection from="merge" to="down" fromLane="1" toLane="0" via=":merge_end_0_0" dir="s" state="M"/>
    <connection from="merge" to="down" fromLane="2" toLane="1" via=":merge_end_0_1" dir="s" state="M"/>
    <connection from="merge" to="down" fromLane="3" toLane="2" via=":merge_end_0_2" dir="s" state="M"/>

    <connection from=":merge_end_0" to="down" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":merge_end_0" to="down" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":merge_end_0" to="down" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":merge_start_0" to="merge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":merge_start_0" to="merge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":merge_start_0" to="merge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":merge_start_0" to="merge" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":ramp_start_0" to="fwy_b" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":ramp_start_0" to="fwy_b" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":ramp_start_0" to="fwy_b" fromLane="2" toLane="3" dir="s" state="M"/>

</net>
