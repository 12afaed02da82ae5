<?xml version="1.0" encoding="UTF-8"?>
<r3dm_edit schema_version="1">
    <name>model-example</name>
    <description>Replace a distorted building by a real model, clearing the ground under it first.</description>
    <dataset>../build/demo/dataset</dataset>
    <crs>EPSG:3006+5613</crs>
    <edit id="tower" kind="model">
        <note>replaces the distorted blob at the east block</note>
        <source>models/arrow_tower.obj</source>
        <position>537276.0 6475362.0 terrain</position>
        <heading>90.0</heading>
        <anchor>base-center</anchor>
        <clear_footprint>
            <height>min</height>
            <blend>3.0</blend>
            <margin>4.0</margin>
        </clear_footprint>
    </edit>
</r3dm_edit>
