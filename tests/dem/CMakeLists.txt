# DEM tests
