# Google Benchmark executables, one per file bench/bench_*.cpp. See BENCHMARKS.md.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(_bench_libs rcnav::engine)
if(TARGET rcnav_sims)
  list(APPEND _bench_libs rcnav::sims)
endif()
# One main() for all (bench/support/bench_main.cpp): Google Benchmark's flags plus --rcnav_threads.
add_library(rcnav_bench_main OBJECT support/bench_main.cpp)
target_link_libraries(rcnav_bench_main PUBLIC rcnav::kernels benchmark::benchmark rcnav_flags)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rcnav_bench_main ${_bench_libs} ${BLAS_LIBRARIES})
endforeach()
