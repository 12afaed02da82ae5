<?xml version="1.0"?>
<!DOCTYPE r3dm_edit [
 <!ENTITY a "aaaaaaaaaa">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;">
]>
<r3dm_edit schema_version="1"><name>&c;</name></r3dm_edit>
