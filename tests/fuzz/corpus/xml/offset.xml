<?xml version="1.0" encoding="UTF-8"?>
<r3dm_edit schema_version="1">
    <name>offset-example</name>
    <description>Raise an embankment across the stream valley by 2.5 m.</description>
    <dataset>../build/demo/dataset</dataset>
    <crs>EPSG:3006+5613</crs>
    <edit id="embankment" kind="offset">
        <dz>2.5</dz>
        <blend>6.0</blend>
        <footprint>
            <polygon>
                <point>536956.0 6475222.0</point>
                <point>537076.0 6475222.0</point>
                <point>537076.0 6475272.0</point>
                <point>536956.0 6475272.0</point>
            </polygon>
        </footprint>
    </edit>
</r3dm_edit>
