target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/operator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/exact_operator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/soe.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fast_operator.cpp)
