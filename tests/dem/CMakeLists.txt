furrow_test(NAME dem_version_test LABEL unit SOURCES version_test.cpp LIBS furrow_dem)
furrow_test(NAME dem_impact_test LABEL physics SOURCES impact_test.cpp LIBS furrow_dem)
