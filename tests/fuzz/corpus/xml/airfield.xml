<?xml version="1.0" encoding="UTF-8"?>
<r3dm_edit schema_version="1">
    <name>airfield</name>
    <description>A small airfield on the demo terrain: a sloping runway, a hill removed, an embankment raised, a distorted building replaced.</description>
    <dataset>../build/demo/dataset</dataset>
    <crs>EPSG:3006+5613</crs>
    <defaults>
        <blend>8.0</blend>
    </defaults>
    <edit id="runway" kind="flatten">
        <note>runway 600 m x 45 m following the ground's slope</note>
        <height>plane</height>
        <blend>12.0</blend>
        <footprint>
            <polygon>
                <point>536726.0 6474847.0</point>
                <point>537326.0 6474847.0</point>
                <point>537326.0 6474892.0</point>
                <point>536726.0 6474892.0</point>
            </polygon>
        </footprint>
    </edit>
    <edit id="remove-hill" kind="flatten">
        <note>the hill west of the threshold is in the approach path</note>
        <height>plane</height>
        <blend>15.0</blend>
        <footprint>
            <polygon>
                <point>536836.0 6475052.0</point>
                <point>536826.87 6475097.92</point>
                <point>536800.85 6475136.85</point>
                <point>536761.92 6475162.87</point>
                <point>536716.0 6475172.0</point>
                <point>536670.08 6475162.87</point>
                <point>536631.15 6475136.85</point>
                <point>536605.13 6475097.92</point>
                <point>536596.0 6475052.0</point>
                <point>536605.13 6475006.08</point>
                <point>536631.15 6474967.15</point>
                <point>536670.08 6474941.13</point>
                <point>536716.0 6474932.0</point>
                <point>536761.92 6474941.13</point>
                <point>536800.85 6474967.15</point>
                <point>536826.87 6475006.08</point>
            </polygon>
        </footprint>
    </edit>
    <edit id="apron" kind="flatten">
        <note>apron drawn in QGIS (EPSG:4326)</note>
        <height>mean</height>
        <footprint>
            <geojson>apron.geojson</geojson>
            <feature_id>apron-1</feature_id>
        </footprint>
    </edit>
    <edit id="embankment" kind="offset">
        <dz>3.0</dz>
        <footprint>
            <polygon>
                <point>536956.0 6475222.0</point>
                <point>537076.0 6475222.0</point>
                <point>537076.0 6475272.0</point>
                <point>536956.0 6475272.0</point>
            </polygon>
        </footprint>
    </edit>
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
