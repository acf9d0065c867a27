# Benchmarks (issue 2, "Performance"). Added by the top-level CMakeLists.txt when Google
# Benchmark is found. Run them through bench/run_sweep_bench.sh, which also times the NumPy
# baseline (bench/sweep_numpy.py) in the same run and writes bench/results/.

# sphdrp_sweep_bench: the 2D square-lattice cubic-spline sweep (4501 q values) and the dense
# curve (10^6 samples at q = 4.02). benchmark::benchmark is PRIVATE: only this program uses it;
# fmt is PRIVATE (the k*dx dump is formatted here).
add_executable(sphdrp_sweep_bench sweep_bench.cpp)
target_link_libraries(sphdrp_sweep_bench PRIVATE sphdrp::core benchmark::benchmark fmt::fmt sphdrp_warnings)
add_subdirectory(duct) # sphdrp_duct_bench (issue 4): bench/duct/CMakeLists.txt
