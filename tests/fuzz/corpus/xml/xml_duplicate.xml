<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <crs>EPSG:3006</crs>
  <edit id="a" kind="flatten">
    <height>5</height>
    <height>6</height>
    <footprint>
      <wkt>POLYGON ((536700 6474900, 536760 6474900, 536760 6474960, 536700 6474900))</wkt>
    </footprint>
  </edit>
</r3dm_edit>
