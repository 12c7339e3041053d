cmake_minimum_required(VERSION 3.25)
project(hotbed VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HOTBED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOTBED_BUILD_BENCH "Build the Google Benchmark kernels" ON)
option(HOTBED_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)

# All dependencies are Debian packages (scripts/setup installs them); nothing is fetched at build time.
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# The 3-D gas's pressure solve (issue 27): hypre's structured-grid multigrid. Debian's libhypre-dev has neither
# a CMake package nor a pkg-config file; it is built against OpenMPI, so MPI is a build dependency too.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE_struct_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
add_library(hotbed_hypre INTERFACE)
target_include_directories(hotbed_hypre SYSTEM INTERFACE ${HYPRE_INCLUDE_DIR})
target_link_libraries(hotbed_hypre INTERFACE ${HYPRE_LIBRARY} MPI::MPI_CXX)
target_compile_definitions(hotbed_hypre INTERFACE OMPI_SKIP_MPICXX)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No errno from sqrt/exp (lets loops with them vectorize); no contraction into fused multiply-adds, so the
# SIMD versions of a kernel (core/simd.hpp) give the same bits as the scalar one.
add_compile_options(-fno-math-errno -ffp-contract=off)
if(HOTBED_NATIVE)
  add_compile_options(-march=native)
endif()

# The library: every .cpp under src/hotbed (one file per concept, see docs/architecture.md).
file(GLOB_RECURSE HOTBED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/hotbed/*.cpp)
add_library(hotbed_lib STATIC ${HOTBED_SOURCES})
# The particle phase's branch-free loops select between results (touching or not, sliding or not). With
# the default -ftrapping-math GCC keeps a division or a product under such a select in a branch, which it
# will not if-convert where there is no masked arithmetic: the SSE2 and AVX2 versions of the 3-D wall loop
# (slab_walls_3d) stayed scalar. Nothing in hotbed reads floating-point exception flags; the results are
# the same bits.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/hotbed/dem/dem_solver.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-trapping-math)
target_include_directories(hotbed_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(hotbed_lib PUBLIC HOTBED_VERSION="${PROJECT_VERSION}")
# hotbed_hypre: the 3-D gas's pressure solve (gas/pressure_3d.hpp), with MPI, which core/mpi_session.hpp starts
# when a run first builds a 3-D gas (a singleton process needs no mpirun).
target_link_libraries(hotbed_lib PUBLIC fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                                        Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::CAIRO hotbed_hypre)

# The 3-D gas's tests and benchmarks name hotbed_gas3d: the library itself now (the 3-D gas is part of the run).
add_library(hotbed_gas3d INTERFACE)
target_link_libraries(hotbed_gas3d INTERFACE hotbed_lib)

add_executable(hotbed ${PROJECT_SOURCE_DIR}/app/main.cpp)
target_link_libraries(hotbed PRIVATE hotbed_lib CLI11::CLI11)

if(HOTBED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per CTest label: tests/unit, tests/verification, tests/slow.
  foreach(label unit verification slow)
    file(GLOB test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${label}/*.cpp)
    if(test_sources)
      add_executable(hotbed_${label}_tests ${test_sources})
      target_include_directories(hotbed_${label}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
      target_link_libraries(hotbed_${label}_tests PRIVATE hotbed_lib GTest::gtest GTest::gtest_main)
      target_compile_definitions(hotbed_${label}_tests PRIVATE
        HOTBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HOTBED_BINARY="$<TARGET_FILE:hotbed>")
      add_dependencies(hotbed_${label}_tests hotbed)
      # Threads that wait sleep instead of spinning: under ctest -j2 on two cores a test's second thread
      # would otherwise spin against the other test's (results do not depend on it)
      gtest_discover_tests(hotbed_${label}_tests PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                           DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
  # The 3-D gas in its own executable, whose main initializes MPI for hypre (core/mpi_session.hpp) and whose
  # leak check is off under AddressSanitizer (OpenMPI's plugins; tests/gas3d/main.cpp): the solvers and the
  # runs with grid.nz > 1. The other executables never start MPI (their cases keep grid.nz = 1).
  file(GLOB gas3d_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/gas3d/*.cpp)
  add_executable(hotbed_gas3d_tests ${gas3d_test_sources})
  target_include_directories(hotbed_gas3d_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(hotbed_gas3d_tests PRIVATE hotbed_gas3d GTest::gtest)
  target_compile_definitions(hotbed_gas3d_tests PRIVATE
    HOTBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HOTBED_BINARY="$<TARGET_FILE:hotbed>")
  add_dependencies(hotbed_gas3d_tests hotbed)
  gtest_discover_tests(hotbed_gas3d_tests PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                       DISCOVERY_TIMEOUT 60)
  # the analysis tools' formulas against hand values (standard-library Python)
  add_test(NAME Tools.HotSpotBalanceSelfTest
           COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/hot_spot_balance.py --self-test)
  set_tests_properties(Tools.HotSpotBalanceSelfTest PROPERTIES LABELS unit)
endif()

if(HOTBED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  set(HOTBED_GAS3D_BENCHES bench_pressure_3d)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # tests/support
    target_link_libraries(${name} PRIVATE hotbed_lib benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE HOTBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # the 3-D gas's kernels need hypre and MPI (their main initializes MPI, core/mpi_session.hpp)
    if(name IN_LIST HOTBED_GAS3D_BENCHES)
      target_link_libraries(${name} PRIVATE hotbed_gas3d)
    endif()
  endforeach()
endif()
