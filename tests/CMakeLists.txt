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
  # A test file's own code at -O1 in Release (the code under test, in the
  # libraries, keeps -O3): a test unit compiles 28-37 % faster
  # (docs/benchmarks.md, "The build"), and its checks barely run faster at -O3.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()
# The module is the test file's first folder (control, model, ..., study).
function(mfstudy_module_of source out)
  string(REGEX REPLACE "/.*" "" module "${source}")
  set(${out} ${module} PARENT_SCOPE)
endfunction()
function(add_mfstudy_test name source)
  add_mfstudy_executable(${name} ${source} ${ARGN})
  mfstudy_module_of(${source} module)
  # Listed when ctest runs, not when the build links (PRE_TEST): the build
  # then does not start every test executable once.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${module})
endfunction()
function(add_mfstudy_suite name source)
  add_mfstudy_executable(${name} ${source} ${ARGN})
  mfstudy_module_of(${source} module)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${module})
endfunction()

# One line per test file, by module, alphabetically; LABELS name the module.
add_mfstudy_test(adaptive_kf_estimator_test control/adaptive_kf_estimator_test.cc mfstudy_control)
add_mfstudy_test(hunt_crossley_kf_estimator_test control/hunt_crossley_kf_estimator_test.cc mfstudy_control)
add_mfstudy_test(jmpi_controller_test control/jmpi_controller_test.cc mfstudy_control)
add_mfstudy_test(kalman_kf_estimator_test control/kalman_kf_estimator_test.cc mfstudy_control)
add_mfstudy_test(motion_force_qp_test control/motion_force_qp_test.cc mfstudy_control)
add_mfstudy_test(primal_dual_certificate_test control/primal_dual_certificate_test.cc mfstudy_control)
add_mfstudy_test(rls_kf_estimator_test control/rls_kf_estimator_test.cc mfstudy_control)
add_mfstudy_test(rnn_solver_test control/rnn_solver_test.cc mfstudy_control)
# A test of the tests: every mutant of the QP assembly must fail motion_force_qp_test.
get_target_property(mfstudy_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME qp_assembly_mutation_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/control/qp_assembly_mutation_test.sh
          ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR} ${mfstudy_eigen_include})
set_tests_properties(qp_assembly_mutation_test PROPERTIES LABELS control)

add_mfstudy_test(contact_law_test model/contact_law_test.cc mfstudy_contact_law)
add_mfstudy_test(inverse_kinematics_test model/inverse_kinematics_test.cc mfstudy_ik)
add_mfstudy_test(kinematics_test model/kinematics_test.cc mfstudy_model)
add_mfstudy_test(plant_test model/plant_test.cc mfstudy_model)

add_mfstudy_test(cylinder_surface_test surfaces/cylinder_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(mesh_surface_test surfaces/mesh_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(plane_surface_test surfaces/plane_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(sphere_surface_test surfaces/sphere_surface_test.cc mfstudy_surfaces)
add_mfstudy_test(surface_test surfaces/surface_test.cc mfstudy_surfaces)

add_mfstudy_test(html_report_test report/html_report_test.cc mfstudy_report)
add_mfstudy_test(osmesa_renderer_test report/osmesa_renderer_test.cc mfstudy_report GIF::GIF)
add_mfstudy_test(plot_test report/plot_test.cc mfstudy_report PNG::PNG)
add_mfstudy_test(text_overlay_test report/text_overlay_test.cc mfstudy_report)
add_mfstudy_test(report_browser_test report/report_browser_test.cc nlohmann_json::nlohmann_json)
add_dependencies(report_browser_test mfstudy)

add_mfstudy_test(cli_test study/app/cli_test.cc nlohmann_json::nlohmann_json)
add_dependencies(cli_test mfstudy)
add_mfstudy_test(compare_command_test study/app/compare_command_test.cc mfstudy_app)
add_mfstudy_test(case_figures_test study/case_report/case_figures_test.cc mfstudy_case_report)
add_mfstudy_test(case_frames_test study/case_report/case_frames_test.cc mfstudy_case_report)
add_mfstudy_test(sweep_report_test study/case_report/sweep_report_test.cc mfstudy_case_report)
add_mfstudy_test(qp_certificate_test study/certify/qp_certificate_test.cc mfstudy_certify mfstudy_run mfstudy_config)
add_mfstudy_test(config_test study/config/config_test.cc mfstudy_config)
add_mfstudy_test(sweep_test study/config/sweep_test.cc mfstudy_config)
add_mfstudy_test(identify_command_test study/app/identify_command_test.cc mfstudy_app)
add_mfstudy_test(identification_study_test study/experiments/identification_study_test.cc mfstudy_experiments)
add_mfstudy_test(identify_test study/identify/identify_test.cc mfstudy_identify)
add_mfstudy_test(certified_run_test study/run/certified_run_test.cc mfstudy_run)
add_mfstudy_test(hostile_runs_test study/run/hostile_runs_test.cc mfstudy_run)
add_mfstudy_suite(paper_study_test study/run/paper_study_test.cc mfstudy_run mfstudy_case_report)
add_mfstudy_suite(planar_fixed_point_test study/run/planar_fixed_point_test.cc mfstudy_run)
add_mfstudy_test(rnn_modes_test study/run/rnn_modes_test.cc mfstudy_run)
add_mfstudy_test(link_clearance_test study/run/link_clearance_test.cc mfstudy_run)
add_mfstudy_test(online_kf_study_test study/run/online_kf_study_test.cc mfstudy_run)
add_mfstudy_test(physical_checks_test study/run/physical_checks_test.cc mfstudy_run)
add_mfstudy_test(run_log_test study/run/run_log_test.cc mfstudy_run ZLIB::ZLIB)
add_mfstudy_test(runner_test study/run/runner_test.cc mfstudy_run)
add_mfstudy_test(stiffness_segments_test study/run/stiffness_segments_test.cc mfstudy_run)
add_mfstudy_test(task_state_test study/run/task_state_test.cc mfstudy_run)
add_mfstudy_test(sensors_test study/run/sensors_test.cc mfstudy_run)
add_mfstudy_test(surfaces_study_test study/run/surfaces_study_test.cc mfstudy_run)

# The shipped scripts that run a study in shards on GNU parallel and on a
# one-node Slurm cluster each test stands up and stops (root and the packages
# needed, else skipped: exit 77). One cluster at a time.
foreach(script parallel_study slurm_study)
  add_test(NAME ${script}_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${script}_test.sh $<TARGET_FILE:mfstudy>)
  set_tests_properties(${script}_test PROPERTIES LABELS scripts SKIP_RETURN_CODE 77
                       RESOURCE_LOCK slurm_cluster TIMEOUT 600)
endforeach()

# Benchmarks: built with the tests, run by scripts/bench.sh (never by ctest).
find_package(benchmark REQUIRED)
add_executable(controller_bench bench/controller_bench.cc)
target_link_libraries(controller_bench PRIVATE mfstudy_run mfstudy_certify mfstudy_identify benchmark::benchmark)
target_compile_definitions(controller_bench PRIVATE MFSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
