<?xml version="1.0"?>
<!DOCTYPE r3dm_edit [<!ENTITY x SYSTEM "file:///etc/passwd">]>
<r3dm_edit schema_version="1"><name>&x;</name></r3dm_edit>
