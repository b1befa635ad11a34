furrow_test(NAME dem_version_test LABEL unit SOURCES version_test.cpp LIBS furrow_dem)
