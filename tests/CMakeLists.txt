find_package(GTest REQUIRED)
include(GoogleTest)

# add_mfstudy_test(NAME SOURCE LIBS...): one gtest executable per test file,
# each test a ctest entry. add_mfstudy_suite(...): the same, but the whole
# file is one ctest entry, for suites that share an expensive SetUpTestSuite.
function(add_mfstudy_executable name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MFSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MFSTUDY_BINARY="$<TARGET_FILE:mfstudy>")
endfunction()
function(add_mfstudy_test name source)
  add_mfstudy_executable(${name} ${source} ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
function(add_mfstudy_suite name source)
  add_mfstudy_executable(${name} ${source} ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

add_mfstudy_test(kinematics_test model/kinematics_test.cc mfstudy_model)
add_mfstudy_test(plane_surface_test surfaces/plane_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(motion_force_qp_test control/motion_force_qp_test.cc mfstudy_control)
add_mfstudy_test(rnn_solver_test control/rnn_solver_test.cc mfstudy_control)
add_mfstudy_test(plant_test model/plant_test.cc mfstudy_model)
add_mfstudy_suite(planar_fixed_point_test study/planar_fixed_point_test.cc mfstudy_study)
add_mfstudy_test(config_test study/config_test.cc mfstudy_study)
add_mfstudy_test(cli_test study/cli_test.cc nlohmann_json::nlohmann_json)
add_dependencies(cli_test mfstudy)
add_mfstudy_test(qp_certificate_test study/qp_certificate_test.cc mfstudy_study)
add_mfstudy_test(rnn_modes_test study/rnn_modes_test.cc mfstudy_study)

# Benchmarks: built with the tests, run by scripts/bench.sh (never by ctest).
find_package(benchmark REQUIRED)
add_executable(controller_bench bench/controller_bench.cc)
target_link_libraries(controller_bench PRIVATE mfstudy_model mfstudy_control mfstudy_surfaces benchmark::benchmark)
target_compile_definitions(controller_bench PRIVATE MFSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_mfstudy_test(jmpi_controller_test control/jmpi_controller_test.cc mfstudy_control)
add_mfstudy_test(cylinder_surface_test surfaces/cylinder_surface_test.cc mfstudy_surfaces)
add_mfstudy_suite(paper_study_test study/paper_study_test.cc mfstudy_study)
add_mfstudy_test(mesh_surface_test surfaces/mesh_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(surfaces_study_test study/surfaces_study_test.cc mfstudy_study)
