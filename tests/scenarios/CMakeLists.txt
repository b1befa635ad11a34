# Scenario tests. Unit: pure geometry, statistics, analytic model, presets (no engine run).
furrow_test(NAME scenarios_unit_test LABEL unit
  SOURCES analytic_test.cpp stats_test.cpp presets_test.cpp hoe_test.cpp measure_test.cpp
          tools_test.cpp
  LIBS furrow_scenarios)

furrow_test(NAME scenarios_bed_test LABEL physics slow SOURCES bed_test.cpp LIBS furrow_scenarios TIMEOUT 900)
furrow_test(NAME scenarios_disc_test LABEL physics slow SOURCES disc_test.cpp LIBS furrow_scenarios TIMEOUT 1500)
furrow_test(NAME scenarios_blade_test LABEL physics slow SOURCES blade_test.cpp LIBS furrow_scenarios TIMEOUT 1500)
furrow_test(NAME scenarios_vane_test LABEL physics slow SOURCES vane_test.cpp LIBS furrow_scenarios TIMEOUT 1500)
furrow_test(NAME scenarios_vane_clay_test LABEL physics slow SOURCES vane_clay_test.cpp LIBS furrow_scenarios TIMEOUT 900)
furrow_test(NAME scenarios_vane_study_order_test LABEL physics slow SOURCES vane_study_order_test.cpp LIBS furrow_scenarios TIMEOUT 900)
