find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(icedem_tests
  unit/test_vec_quat.cpp
  unit/test_neighbor_list.cpp
  unit/test_geometry.cpp
  unit/test_mesh.cpp
  unit/test_stl.cpp
  unit/test_timestep.cpp
  unit/test_sheet.cpp
  physics/test_contact.cpp
  physics/test_bond.cpp
  physics/test_conservation.cpp
  physics/test_structures.cpp
  physics/test_water.cpp
)
target_include_directories(icedem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icedem_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
gtest_discover_tests(icedem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The allocation counter replaces the global operator new, which the sanitizers' own allocator
# owns in the sanitizer build: there the test is left out.
if(NOT ICEDEM_SANITIZE)
  add_executable(icedem_alloc_tests unit/test_no_alloc.cpp)
  target_link_libraries(icedem_alloc_tests PRIVATE icedem_core icedem_warnings GTest::gtest_main)
  gtest_discover_tests(icedem_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

add_test(NAME cli.version COMMAND icedem --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "icedem [0-9]+\\.[0-9]+")
add_test(NAME cli.help COMMAND icedem --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "bench.*demo|demo.*bench")
add_test(NAME cli.bench_help COMMAND icedem bench --help)
set_tests_properties(cli.bench_help PROPERTIES PASS_REGULAR_EXPRESSION "--nx")
add_test(NAME cli.demo_help COMMAND icedem demo --help)
set_tests_properties(cli.demo_help PROPERTIES PASS_REGULAR_EXPRESSION "--duration")
add_test(NAME cli.bad_option_exit_2
         COMMAND sh -c "\"$1\" bench --nx -5; test $? -eq 2" sh $<TARGET_FILE:icedem>)
add_test(NAME cli.demo_time_step_override
         COMMAND sh -c "\"$1\" demo --out \"$2\" --force --duration 0.002 --time-step 1e-5"
                 sh $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/demo-override)
set_tests_properties(cli.demo_time_step_override PROPERTIES
  PASS_REGULAR_EXPRESSION "time step 1e-05 s \\(set; the automatic choice would be")
add_test(NAME cli.demo_refuses_to_overwrite
         COMMAND sh -c "mkdir -p \"$2\"; \"$1\" demo --out \"$2\" --duration 0.001; test $? -eq 2"
                 sh $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/demo-existing)
add_test(NAME cli.bench_json COMMAND icedem bench --nx 20 --ny 20 --steps 50 --threads 1)
set_tests_properties(cli.bench_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"particle_steps_per_s\".*\"state_hash\"")

# the code follows .clang-format
add_test(NAME format.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-format.sh)
