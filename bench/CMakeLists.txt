find_package(benchmark REQUIRED)
add_executable(icedem_bench micro.cpp)
target_link_libraries(icedem_bench PRIVATE icedem_core icedem_warnings benchmark::benchmark)
