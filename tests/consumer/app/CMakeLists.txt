# A researcher's own project that links the installed rcnav library.
cmake_minimum_required(VERSION 3.25)
project(rcnav_consumer LANGUAGES CXX)
find_package(rcnav CONFIG REQUIRED COMPONENTS kernels engine)
add_executable(rcnav_consumer main.cpp)
target_link_libraries(rcnav_consumer PRIVATE rcnav::engine)

# Test hook (tests/consumer/run_consumer.cmake): a shared rcnav's kernels and engine must not
# pull in the config, format, physics or JSON libraries.
if(RCNAV_CONSUMER_EXPECT_LIGHT)
  foreach(t fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::ODE BLAS::BLAS CHOLMOD::CHOLMOD)
    if(TARGET ${t})
      message(FATAL_ERROR "consumer: find_package(rcnav COMPONENTS kernels engine) brought in ${t}")
    endif()
  endforeach()
endif()
