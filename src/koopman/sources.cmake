target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/dictionary_spec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionary.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/basic.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/polynomial.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/rbf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/trig.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/delay.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/input_product.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dictionaries/concatenation.cpp)
target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectories.cpp
  ${CMAKE_CURRENT_LIST_DIR}/model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/identify.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lifted_pairs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_closed_form.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_ceres.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_irls.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_lbfgs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_stability.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fit_control.cpp
  ${CMAKE_CURRENT_LIST_DIR}/validate.cpp)
