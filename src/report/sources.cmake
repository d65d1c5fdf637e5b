target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/gnuplot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp)
