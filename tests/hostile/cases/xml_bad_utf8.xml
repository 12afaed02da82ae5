<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <crs>EPSG:3006+5613</crs>
  <name>ÿþ</name>
</r3dm_edit>
