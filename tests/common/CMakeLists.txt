# Tests of sphdrp/common (progress, SHA-256; the field tables are tested through the commands,
# in tests/apps/fields_test.cpp). The headers beside this file are the tests' shared helpers.
sphdrp_test_sources(core
  progress_test.cpp
  sha256_test.cpp
)
