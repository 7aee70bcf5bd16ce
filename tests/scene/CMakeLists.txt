tumbler_gtest(scene_geometry_test SOURCES scene_geometry_test.cpp LIBS dem reduced LABEL fast TIMEOUT 120)
