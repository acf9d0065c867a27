# Tests of sphdrp/plan (engineer "stability", issue 6).
sphdrp_add_test(sphdrp_planner_test SOURCES planner_test.cpp LIBS sphdrp::plan)
# Stability at the extremes on the duct solver (uses the designed kernel in tests/plan/data).
sphdrp_add_test(sphdrp_stability_extremes_test SOURCES stability_extremes_test.cpp LIBS sphdrp::acoustics)
