# Tests of sphdrp/kernels (moment identities over every built-in kernel and dimension).
sphdrp_add_test(sphdrp_kernel_test SOURCES kernel_test.cpp)
target_include_directories(sphdrp_kernel_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
