# Each tests/test_*.cpp is one GoogleTest program against the PETSc-free core;
# tests/petsc_real_*.cpp and tests/petsc_complex_*.cpp link one PETSc flavour.
# Tests that take longer than a minute carry the label "long" and stay out of
# the default run (ctest -LE long); see README.
file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sdeu_core GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# a GoogleTest program against one PETSc flavour, named after its source
function(sdeu_petsc_test_program src flavour)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sdeu_petsc_${flavour} GTest::gtest)
endfunction()

foreach(flavour real complex)
  file(GLOB PT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/petsc_${flavour}_*.cpp)
  foreach(src ${PT})
    get_filename_component(name ${src} NAME_WE)
    sdeu_petsc_test_program(${src} ${flavour})
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
endforeach()

# MPI agreement tests (issue 16): the same program on 1, 2 and 3 ranks
# (3: an uneven split; --oversubscribe past the 2 cores of a small machine).
foreach(flavour real complex)
  file(GLOB MT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi_${flavour}_*.cpp)
  foreach(src ${MT})
    get_filename_component(name ${src} NAME_WE)
    sdeu_petsc_test_program(${src} ${flavour})
    foreach(np 1 2 3)
      add_test(NAME ${name}_np${np} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
               ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
      set_tests_properties(${name}_np${np} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endforeach()
    # the permuted partitions (mesh/partition.hpp): halves along j then i
    # slabs; 3 ranks: one half whole, the other cut in two
    foreach(np 2 3)
      add_test(NAME ${name}_np${np}_ji COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
               ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS} -grid_partition ji)
      set_tests_properties(${name}_np${np}_ji PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endforeach()
  endforeach()
endforeach()

# Command-line tests: scripts run against the installed programs.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(src ${CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${src} $<TARGET_FILE:sdeu> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli_${name} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  if(name MATCHES "_long$")
    set_tests_properties(cli_${name} PROPERTIES LABELS long TIMEOUT 7200)
  endif()
endforeach()
