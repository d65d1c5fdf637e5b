target_sources(koopctl PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schema.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schema_eigen.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/error.cpp
  ${CMAKE_CURRENT_LIST_DIR}/input_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json_text.cpp
  ${CMAKE_CURRENT_LIST_DIR}/multisine.cpp
  ${CMAKE_CURRENT_LIST_DIR}/resources.cpp)
# core/dist.hpp: over MPI, or the one-process fallback. Compiled alone in unity builds, so that
# <mpi.h> and its macros stay out of other files' batches.
if(KOOPCTL_MPI)
  set(KOOPCTL_DIST_SOURCE ${CMAKE_CURRENT_LIST_DIR}/dist_mpi.cpp)
  set_source_files_properties(${KOOPCTL_DIST_SOURCE} PROPERTIES
    INCLUDE_DIRECTORIES "$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_INCLUDE_DIRECTORIES>"
    COMPILE_DEFINITIONS "$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_COMPILE_DEFINITIONS>"
    COMPILE_OPTIONS "$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_COMPILE_OPTIONS>")
else()
  set(KOOPCTL_DIST_SOURCE ${CMAKE_CURRENT_LIST_DIR}/dist_serial.cpp)
endif()
target_sources(koopctl PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dist_common.cpp ${KOOPCTL_DIST_SOURCE})
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/dist_common.cpp ${KOOPCTL_DIST_SOURCE}
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
