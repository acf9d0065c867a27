# sphdrp::plan — cost and error models and the resolution planner (issue 6).
add_library(sphdrp_plan
  cost_model.cpp
  planner.cpp
)
add_library(sphdrp::plan ALIAS sphdrp_plan)
target_compile_features(sphdrp_plan PUBLIC cxx_std_20)
# sphdrp::core is PUBLIC (Kernel, Integrator and the fully discrete types appear in the headers).
# sphdrp::acoustics is PRIVATE: only calibrate_cost_model() times the duct solver, inside
# cost_model.cpp. fmt is PRIVATE (messages are formatted inside).
target_link_libraries(sphdrp_plan
  PUBLIC sphdrp::core
  PRIVATE sphdrp::acoustics fmt::fmt sphdrp_warnings)
