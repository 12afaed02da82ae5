<?xml version="1.0"?>
<r3dm_edit schema_version="1">
  <crs>EPSG:3006+5613</crs>
  <edit id="a&#0;b" kind="offset">
    <dz>1</dz>
    <footprint><polygon><point>536900 6475100</point><point>536950 6475100</point><point>536950 6475150</point></polygon></footprint>
  </edit>
</r3dm_edit>
