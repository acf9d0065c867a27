# sphdrp_duct_bench (issue 4, "Targets"; issue 6 adds single precision): the duct solver on about
# 10^6 particles, assembled (double and single precision)
# against naive operator, with a STREAM-style triad in the same run. benchmark::benchmark,
# OpenMP (the triad's threads) and fmt are PRIVATE: only this program uses them.
if(TARGET sphdrp_acoustics)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  add_executable(sphdrp_duct_bench ../duct_bench.cpp)
  target_link_libraries(sphdrp_duct_bench PRIVATE sphdrp::acoustics benchmark::benchmark OpenMP::OpenMP_CXX fmt::fmt
                                                  sphdrp_warnings)
endif()
