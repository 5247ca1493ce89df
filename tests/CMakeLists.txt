# The Catch2 tests live in tests/<layer>/test_*.cpp; every case is registered with CTest as
# "<layer>/<case name>" and runs as its own process.
#
# By default each layer's files form one executable built in unity batches: the suite compiles
# in about half the time (Eigen and Catch2 templates instantiated once per batch instead of once
# per file, 5 links instead of 63), which is what keeps CI within its budget on 2 cores.
# -DRCNAV_TEST_UNITY=OFF gives one executable per file, for quick rebuilds while editing a test.
option(RCNAV_TEST_UNITY "One test executable per layer, compiled in unity batches" ON)
set(RCNAV_TEST_UNITY_BATCH 4 CACHE STRING "Test files per unity batch (RCNAV_TEST_UNITY=ON)")
include(Catch)
add_library(rcnav_catch_main OBJECT catch_main.cpp)
target_link_libraries(rcnav_catch_main PUBLIC Catch2::Catch2)

set(RCNAV_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
function(rcnav_add_test_executable exe folder)
  add_executable(${exe} ${ARGN})
  target_link_libraries(${exe} PRIVATE rcnav_catch_main ${libraries} rcnav_flags)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  if(folder STREQUAL "experiments")
    # Experiment tests may check an experiment's internal parts (experiments/src/<chapter>/).
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/experiments/src)
  endif()
  target_compile_definitions(${exe} PRIVATE
    RCNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RCNAV_BINARY_DIR="${PROJECT_BINARY_DIR}"
    RCNAV_EXE="$<TARGET_FILE:rcnav>")
  add_dependencies(${exe} rcnav)
  # --warn NoTests: a case whose name CTest mangled matches nothing and must fail, not pass.
  catch_discover_tests(${exe} TEST_PREFIX "${folder}/" EXTRA_ARGS --warn NoTests
    PROPERTIES TIMEOUT 600)
endfunction()

function(rcnav_add_tests folder)
  set(libraries ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  # catch_discover_tests keeps the names in a CMake list: a ";" splits a case in two and a "["
  # or "]" merges the cases after it into one, and the pieces then match no case at all.
  foreach(src ${tests})
    file(STRINGS ${src} bad REGEX "TEST_CASE\\(\"[^\"]*[][;][^\"]*\"")
    if(bad)
      message(FATAL_ERROR "${src}: a test name contains ';', '[' or ']', which CTest cannot register: ${bad}")
    endif()
  endforeach()
  if(RCNAV_TEST_UNITY)
    rcnav_add_test_executable(${folder}_tests ${folder} ${tests})
    set_target_properties(${folder}_tests PROPERTIES
      UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${RCNAV_TEST_UNITY_BATCH})
  else()
    foreach(src ${tests})
      get_filename_component(name ${src} NAME_WE)
      rcnav_add_test_executable(${folder}_${name} ${folder} ${src})
    endforeach()
  endif()
endfunction()

rcnav_add_tests(kernels rcnav::kernels)
rcnav_add_tests(engine rcnav::engine)
rcnav_add_tests(cli rcnav::engine)
if(TARGET rcnav_sims)
  rcnav_add_tests(sims rcnav::sims)
endif()
if(TARGET rcnav_experiments)
  rcnav_add_tests(experiments rcnav::experiments)
endif()
add_subdirectory(consumer)

# The C++ example of the docs (docs/engine.md, "Example"): built against the engine and run;
# it exits 0 only when it reaches the NRMSE it documents.
add_executable(example_mackey_glass ${PROJECT_SOURCE_DIR}/docs/examples/mackey_glass.cpp)
target_link_libraries(example_mackey_glass PRIVATE rcnav::engine rcnav_flags)
add_test(NAME examples/mackey_glass COMMAND example_mackey_glass)
set_tests_properties(examples/mackey_glass PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "NRMSE 0\\.0[0-3]")

# The SLURM job-array templates (scripts/slurm/, docs/cluster.md), run here with faked array
# tasks and a fake sbatch: shards merge into the single-process table byte for byte.
add_test(NAME scripts/slurm_templates
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_templates.sh $<TARGET_FILE:rcnav> ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts/slurm_templates PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "slurm: ok")
