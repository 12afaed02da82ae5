<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <crs>EPSG:3006</crs>
  <edit id="a" kind="flatten">
    <hieght>5</hieght>
    <footprint>
      <polygon>
        <point>536700 6474900</point>
        <point>536760 6474900</point>
        <point>536760 6474960</point>
      </polygon>
    </footprint>
  </edit>
</r3dm_edit>
