<?xml version="1.0"?>
<r3dm_edit schema_version="one">
  <crs>EPSG:3006</crs>
</r3dm_edit>
