# Scenario tests. Unit: pure geometry, statistics, analytic model, presets (no engine run).
furrow_test(NAME scenarios_unit_test LABEL unit
  SOURCES analytic_test.cpp stats_test.cpp presets_test.cpp hoe_test.cpp measure_test.cpp
          tools_test.cpp
  LIBS furrow_scenarios)
