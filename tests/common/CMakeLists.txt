# Tests of sphdrp/common (this folder also holds the helpers every test includes).
sphdrp_test_sources(core
  progress_test.cpp
)
