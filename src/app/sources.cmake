target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/claims.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collect.cpp
  ${CMAKE_CURRENT_LIST_DIR}/guard.cpp
  ${CMAKE_CURRENT_LIST_DIR}/identify.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plot_validation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce_beyond.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce_figures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce_steps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce_summary.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reproduce_tuning.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schema.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schema_markdown.cpp
  ${CMAKE_CURRENT_LIST_DIR}/select.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tune.cpp)
