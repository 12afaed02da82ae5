<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <name>broken</name>
  <edit id="a" kind="flatten">
</r3dm_edit>
