target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/controller.cpp
  ${CMAKE_CURRENT_LIST_DIR}/factory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/controllers/excitation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/controllers/fosmc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/controllers/kfosmc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/controllers/koopman_mpc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/controllers/pid.cpp)
