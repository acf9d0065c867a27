# Tests of sphdrp/lattice (neighbour shells, volumes, symmetry).
sphdrp_add_test(sphdrp_lattice_test SOURCES lattice_test.cpp)
target_include_directories(sphdrp_lattice_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
