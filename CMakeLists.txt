cmake_minimum_required(VERSION 3.18)
project(sdeu LANGUAGES C CXX)

# sdeu: small-disturbance Euler in the frequency domain, solved directly.
#
# One PETSc-free core (grids, metrics, kernels, residual, Jacobian blocks) is
# built once; the PETSc layer (solvers, matrix assembly, preconditioners, the
# sub-commands) is built twice, against the real and the complex PETSc 3.18.
# The two PETSc flavours share symbol names, so every executable links one:
#   sdeu-real    : grid, steady, unsteady   (no complex arithmetic)
#   sdeu-complex : lfd, flutter             (complex amplitudes)
#   sdeu         : the command users call; it runs the right one of the two.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
# -Wno-psabi: the SIMD kernels (src/simd) pass AVX vectors between always-inlined
# functions, which GCC notes as an ABI change for the baseline clone
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-psabi)
# nothing reads errno after a math call: without it, sqrt is one instruction
# that vectorizes (the grid deformation's weights), not a call guarded by a test
add_compile_options(-fno-math-errno)

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(GTest REQUIRED)
# CGNS grid and solution files (Debian libcgns-dev, CGNS 3.4 on HDF5). The
# shared libcgns carries its own dependency on the serial HDF5, whose symbols
# are versioned (HDF5_SERIAL_*), so it coexists with the MPI HDF5 that PETSc
# links; nothing of sdeu calls HDF5 directly.
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)

set(PETSC_ARCH_DIR /usr/lib/petscdir/petsc3.18 CACHE PATH "PETSc 3.18 installation holding both flavours")

# --- PETSc-free core --------------------------------------------------------
file(GLOB SDEU_CORE_SOURCES CONFIGURE_DEPENDS
  src/mesh/*.cpp src/physics/*.cpp src/io/*.cpp src/cli/option_table.cpp src/solvers/flutter_*.cpp jacobian/jacobian_csr.cpp jacobian/block_product.cpp precond/block_ilu.cpp)
add_library(sdeu_core STATIC ${SDEU_CORE_SOURCES})
# the block ILU's triangular solves are the hottest loops of a frequency
# sweep: vectorized, and complex products without the C99 Annex G inf/nan
# recovery calls (-fcx-limited-range; the factors are finite)
set_source_files_properties(precond/block_ilu.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fcx-limited-range")
target_include_directories(sdeu_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sdeu_core PUBLIC Eigen3::Eigen ${CGNS_LIBRARY})
target_include_directories(sdeu_core PUBLIC ${CGNS_INCLUDE_DIR})
target_compile_definitions(sdeu_core PUBLIC SDEU_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SDEU_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")

# The interpreter of the figure and summary scripts (`sdeu run`): the first
# candidate with matplotlib. A pyenv shim on PATH costs about 0.3 s a start
# and its interpreter may lack matplotlib (the scripts then start a second one).
set(SDEU_PYTHON "" CACHE STRING "python3 for scripts/run_report.py (empty: detect)")
if(NOT SDEU_PYTHON)
  set(SDEU_PYTHON python3)
  foreach(candidate /usr/bin/python3 /usr/local/bin/python3)
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import matplotlib" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(SDEU_PYTHON ${candidate})
        break()
      endif()
    endif()
  endforeach()
endif()
set_source_files_properties(src/cli/run_report.cpp PROPERTIES COMPILE_DEFINITIONS SDEU_PYTHON="${SDEU_PYTHON}")

# --- PETSc layer, once per flavour -------------------------------------------
# shared by both flavours; then what only real (steady, time domain) and only
# complex (frequency domain) work needs
file(GLOB SDEU_PETSC_SOURCES CONFIGURE_DEPENDS
  src/cli/app_grid.cpp src/cli/app_common.cpp src/cli/options.cpp src/cli/check_options.cpp jacobian/jacobian_assembly.cpp
  src/cli/wing_sections.cpp
  jacobian/rank_one_operator.cpp
  src/parallel/*.cpp
  src/solvers/steady_*.cpp src/solvers/newton_globalization.cpp src/solvers/grid_sequencing.cpp)
file(GLOB SDEU_PETSC_REAL_SOURCES CONFIGURE_DEPENDS
  src/solvers/unsteady_*.cpp src/cli/app_steady.cpp
  src/cli/app_unsteady.cpp src/cli/app_aeroelastic.cpp)
file(GLOB SDEU_PETSC_COMPLEX_SOURCES CONFIGURE_DEPENDS
  jacobian/shifted_operator.cpp src/solvers/lfd_*.cpp precond/frequency_sweep_solver.cpp precond/solution_space_guess.cpp
  src/cli/app_lfd.cpp src/cli/app_flutter.cpp src/cli/flutter_schur_stage.cpp src/cli/run_report.cpp)

function(sdeu_petsc_flavour flavour)
  set(pcdir ${PETSC_ARCH_DIR}/x86_64-linux-gnu-${flavour}/lib/pkgconfig)
  set(ENV{PKG_CONFIG_PATH} ${pcdir})
  pkg_check_modules(PETSC_${flavour} REQUIRED IMPORTED_TARGET GLOBAL petsc)
  string(TOUPPER ${flavour} FLAVOUR)
  add_library(sdeu_petsc_${flavour} STATIC ${SDEU_PETSC_SOURCES} ${SDEU_PETSC_${FLAVOUR}_SOURCES})
  target_link_libraries(sdeu_petsc_${flavour} PUBLIC sdeu_core PkgConfig::PETSC_${flavour} MPI::MPI_CXX MPI::MPI_C)
  add_executable(sdeu-${flavour} src/cli/main_petsc.cpp)
  target_link_libraries(sdeu-${flavour} PRIVATE sdeu_petsc_${flavour})
endfunction()
sdeu_petsc_flavour(real)
sdeu_petsc_flavour(complex)

add_executable(sdeu src/cli/main.cpp)
target_compile_definitions(sdeu PRIVATE SDEU_VERSION="0.1")
target_link_libraries(sdeu PRIVATE sdeu_core)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
