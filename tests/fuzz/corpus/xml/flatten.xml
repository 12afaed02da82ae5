<?xml version="1.0" encoding="UTF-8"?>
<r3dm_edit schema_version="1">
    <name>flatten-example</name>
    <description>Remove a badly reconstructed building: flatten its blob to the lowest ground around it.</description>
    <dataset>../build/demo/dataset</dataset>
    <crs>EPSG:3006+5613</crs>
    <edit id="remove-blob" kind="flatten">
        <note>photogrammetric blob where a warehouse was torn down</note>
        <height>min</height>
        <blend>4.0</blend>
        <footprint>
            <polygon>
                <point>536849.5 6474922.07</point>
                <point>536896.54 6474912.53</point>
                <point>536902.5 6474941.93</point>
                <point>536855.46 6474951.47</point>
            </polygon>
        </footprint>
    </edit>
</r3dm_edit>
