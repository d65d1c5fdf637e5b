koopctl_add_test(sim
  ${CMAKE_CURRENT_SOURCE_DIR}/integrators_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reference_disturbance_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simulation_test.cpp)
