# Tests of sphdrp/dispersion, one file per header (tests mirror src/); the stability files
# (symbol maximum, integrators, fully discrete dispersion) are issue 6's.
sphdrp_test_sources(core
  stencil_test.cpp
  gradient_operator_test.cpp
  modified_wavenumber_test.cpp
  deviating_point_test.cpp
  direction_search_test.cpp
  sweep_test.cpp
  spectral_radius_test.cpp
  time_integrator_test.cpp
  fully_discrete_test.cpp
  fully_discrete_measures_test.cpp
  resolution_test.cpp
)
# The deviating point's test installs a GSL error handler (GSL is a private dependency of core).
target_link_libraries(sphdrp_core_tests PRIVATE PkgConfig::GSL)
