<?xml version="1.0"?>
<manifest schema_version="1"/>
