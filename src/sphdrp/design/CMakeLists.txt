# sphdrp::design — kernel optimisation over NLopt (issue 3).
add_library(sphdrp_design
  design.cpp
  design_problem.cpp
  objectives.cpp
  search.cpp
  measurement.cpp
  shape_model.cpp
  nlopt_solver.cpp
  radius_search.cpp
)
add_library(sphdrp::design ALIAS sphdrp_design)
set_target_properties(sphdrp_design PROPERTIES EXPORT_NAME design) # exported as sphdrp::design
target_compile_features(sphdrp_design PUBLIC cxx_std_20)
target_compile_definitions(sphdrp_design PRIVATE SPHDRP_VERSION="${PROJECT_VERSION}")
# sphdrp::core is PUBLIC (DesignRequest/DesignResult hold its types: Kernel, KernelFile,
# LatticeKind, Criterion). NLopt is PRIVATE: the nlopt_opt handle lives behind RAII in
# nlopt_solver.cpp and no NLopt type reaches a header. Eigen is PRIVATE (the KKT and
# least-squares solves are inside the .cpp files); fmt is PRIVATE (messages).
target_link_libraries(sphdrp_design
  PUBLIC sphdrp::core
  PRIVATE NLopt::nlopt Eigen3::Eigen fmt::fmt $<BUILD_INTERFACE:sphdrp_warnings>)
