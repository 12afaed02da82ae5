<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <crs>EPSG:3006+5613</crs>
  <edit id="e" kind="offset">
    <dz>1</dz>
    <footprint><geojson>../outside/a.geojson</geojson></footprint>
  </edit>
</r3dm_edit>
