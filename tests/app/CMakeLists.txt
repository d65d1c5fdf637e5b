koopctl_add_test(app LONG "ReproduceTest.*:KillTest.*"
  ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/compare_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/control_fit_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/hardening_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/koopman_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/malformed_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nothing_lost_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robust_cli_test.cpp

  ${CMAKE_CURRENT_SOURCE_DIR}/identify_workflow_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.cpp)
add_dependencies(app_test koopctl_cli)
if(KOOPCTL_SANITIZE)
  target_compile_definitions(app_test PRIVATE KOOPCTL_SANITIZED=1)
endif()

# `sweep` under mpiexec (FindMPI's launcher): the same bytes for -np 2 and 3 as for one process,
# and failures on any rank exit 2 with one line, write nothing and do not hang.
if(KOOPCTL_MPI)
  foreach(mode IN ITEMS same fail)
    add_test(NAME app.mpi.sweep_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh ${mode} ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG}
                     $<TARGET_FILE:koopctl_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep_${mode})
    set_tests_properties(app.mpi.sweep_${mode} PROPERTIES TIMEOUT 300)
  endforeach()
  # `tune` likewise (each evaluation's scenarios split over the ranks), and `select` (candidates x
  # folds dealt to the ranks).
  foreach(verb IN ITEMS tune select)
    foreach(mode IN ITEMS same fail)
      add_test(NAME app.mpi.${verb}_${mode}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_${verb}_test.sh ${mode} ${MPIEXEC_EXECUTABLE}
                       ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:koopctl_cli> ${PROJECT_SOURCE_DIR}
                       ${CMAKE_CURRENT_BINARY_DIR}/mpi_${verb}_${mode})
      set_tests_properties(app.mpi.${verb}_${mode} PROPERTIES TIMEOUT 300)
    endforeach()
  endforeach()
endif()

# `identify` under mpiexec: the same model bytes for -np 2 and 3 as for one process and
# --threads 2; a bad config, a data file missing on one rank and ranks reading different data
# exit 2 with one line, write nothing and do not hang.
if(KOOPCTL_MPI)
  foreach(mode IN ITEMS same fail)
    add_test(NAME app.mpi.identify_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_identify_test.sh ${mode} ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG}
                     $<TARGET_FILE:koopctl_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_identify_${mode})
    set_tests_properties(app.mpi.identify_${mode} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
