# Tests of sphdrp/plan (engineer "stability", issue 6).
sphdrp_add_test(sphdrp_planner_test SOURCES planner_test.cpp LIBS sphdrp::plan)
