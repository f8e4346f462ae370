find_package(GTest REQUIRED)
include(GoogleTest)

# The tests mirror the modules (tests/<module>/x_test.cc), and each module's
# files build one gtest executable (add_mfstudy_tests), compiled as a unity
# build in batches: a test file spends about 5 s on the headers it shares
# with its neighbours, so 40 files compiled apart spent most of their time
# there (docs/benchmarks.md, "The build"). Each test is still its own ctest
# entry and runs in its own process. add_mfstudy_suite: one file, one ctest
# entry, for suites that share an expensive SetUpTestSuite.
function(add_mfstudy_executable name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MFSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MFSTUDY_BINARY="$<TARGET_FILE:mfstudy>")
  # A test file's own code at -O1 in Release (the code under test, in the
  # libraries, keeps -O3): a test unit compiles 28-37 % faster
  # (docs/benchmarks.md, "The build"), and its checks barely run faster at -O3.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  # Some tests run the program itself.
  add_dependencies(${name} mfstudy)
endfunction()
# add_mfstudy_tests(NAME SOURCES files... LIBS libraries...): NAME's module
# is its files' first folder (control, model, ..., study).
function(add_mfstudy_tests name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  add_mfstudy_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${MFSTUDY_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 4)
  # As for the study's rooms (study/CMakeLists.txt).
  target_compile_options(${name} PRIVATE
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  list(GET arg_SOURCES 0 first)
  string(REGEX REPLACE "/.*" "" module "${first}")
  # Listed when ctest runs, not when the build links (PRE_TEST): the build
  # then does not start every test executable once.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${module})
endfunction()
# A test whose optional dependency is missing: reported skipped, with why.
function(add_skipped_test name label reason)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo
                                "skipped: ${reason} (scripts/deps.sh installs them)")
  set_tests_properties(${name} PROPERTIES LABELS ${label} SKIP_REGULAR_EXPRESSION "skipped:")
endfunction()
function(add_mfstudy_suite name source)
  add_mfstudy_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS study)
endfunction()

# One executable per module, its files alphabetically.
add_mfstudy_tests(control_tests
  SOURCES
    control/adaptive_kf_estimator_test.cc
    control/force_loop_model_test.cc
    control/hunt_crossley_kf_estimator_test.cc
    control/jmpi_controller_test.cc
    control/kf_estimator_factory_test.cc
    control/kalman_kf_estimator_test.cc
    control/motion_force_qp_test.cc
    control/primal_dual_certificate_test.cc
    control/rls_kf_estimator_test.cc
    control/rnn_solver_test.cc
  LIBS mfstudy_control)
# A test of the tests: every mutant of the QP assembly must fail motion_force_qp_test.
get_target_property(mfstudy_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME qp_assembly_mutation_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/control/qp_assembly_mutation_test.sh
          ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR} ${mfstudy_eigen_include})
set_tests_properties(qp_assembly_mutation_test PROPERTIES LABELS control)

add_mfstudy_tests(model_tests
  SOURCES
    model/contact_law_test.cc
    model/inverse_kinematics_test.cc
    model/joint_servo_test.cc
    model/kinematics_test.cc
    model/plant_test.cc
  LIBS mfstudy_contact_law mfstudy_ik mfstudy_model)

# The dynamics against Orocos KDL, built from the URDFs by KDL's own parser
# (test-only dependencies: liborocos-kdl-dev, libkdl-parser-dev). Where they
# are missing the test says so and is reported skipped.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OROCOS_KDL IMPORTED_TARGET orocos_kdl)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(KDL_PARSER_LIBRARY kdl_parser)
if(OROCOS_KDL_FOUND AND KDL_PARSER_INCLUDE_DIR AND KDL_PARSER_LIBRARY)
  add_mfstudy_executable(kdl_dynamics_test model/kdl_dynamics_test.cc)
  target_include_directories(kdl_dynamics_test PRIVATE ${KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(kdl_dynamics_test PRIVATE mfstudy_model PkgConfig::OROCOS_KDL
                        ${KDL_PARSER_LIBRARY} GTest::gtest_main)
  gtest_discover_tests(kdl_dynamics_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS model)
else()
  add_skipped_test(kdl_dynamics_test model "Orocos KDL or kdl_parser not found")
endif()

# The MuJoCo engine against Simbody and MuJoCo's own URDF import, where the
# build has MuJoCo.
if(MFSTUDY_HAVE_MUJOCO)
  add_mfstudy_executable(mujoco_plant_test model/mujoco_plant_test.cc)
  target_link_libraries(mujoco_plant_test PRIVATE mfstudy_model GTest::gtest_main)
  gtest_discover_tests(mujoco_plant_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS model)
else()
  add_skipped_test(mujoco_plant_test model "MuJoCo not found (libmujoco-dev)")
endif()

add_mfstudy_tests(surfaces_tests
  SOURCES
    surfaces/cylinder_surface_test.cc
    surfaces/mesh_surface_test.cc
    surfaces/plane_surface_test.cc
    surfaces/sphere_surface_test.cc
    surfaces/surface_test.cc
  LIBS mfstudy_surfaces)

add_mfstudy_tests(report_tests
  SOURCES
    report/osmesa_renderer_test.cc
    report/plot_test.cc
    report/text_overlay_test.cc
  LIBS mfstudy_report GIF::GIF PNG::PNG nlohmann_json::nlohmann_json)

add_mfstudy_tests(study_tests
  SOURCES
    study/app/cli_test.cc
    study/app/compare_command_test.cc
    study/app/identify_command_test.cc
    study/app/publish_test.cc
    study/app/run_cache_test.cc
    study/case_report/case_figures_test.cc
    study/case_report/case_frames_test.cc
    study/case_report/not_ok_groups_test.cc
    study/case_report/paper_comparison_test.cc
    study/case_report/sweep_report_test.cc
    study/certify/qp_certificate_test.cc
    study/config/config_test.cc
    study/config/sweep_test.cc
    study/experiments/identification_study_test.cc
    study/identify/identify_test.cc
    study/page/html_page_test.cc
    study/page/page_browser_test.cc
    study/run/certified_run_test.cc
    study/run/force_stability_test.cc
    study/run/hostile_runs_test.cc
    study/run/link_clearance_test.cc
    study/run/online_kf_study_test.cc
    study/run/physical_checks_test.cc
    study/run/rnn_modes_test.cc
    study/run/run_log_test.cc
    study/run/run_metrics_test.cc
    study/run/runner_test.cc
    study/run/sensors_test.cc
    study/run/stiffness_segments_test.cc
    study/run/surfaces_study_test.cc
    study/run/task_state_test.cc
  LIBS mfstudy_app mfstudy_page mfstudy_case_report mfstudy_experiments
    mfstudy_identify mfstudy_certify mfstudy_run mfstudy_config ZLIB::ZLIB)

add_mfstudy_suite(paper_study_test study/run/paper_study_test.cc mfstudy_run mfstudy_case_report)
add_mfstudy_suite(dynamic_study_test study/run/dynamic_study_test.cc mfstudy_run)
add_mfstudy_suite(engines_study_test study/run/engines_study_test.cc mfstudy_run mfstudy_identify)
add_mfstudy_suite(stability_study_test study/run/stability_study_test.cc mfstudy_run mfstudy_case_report)
add_mfstudy_suite(planar_fixed_point_test study/run/planar_fixed_point_test.cc mfstudy_run)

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

# The Python module's tests (pytest, Debian's interpreter), where the module
# is built and numpy, pandas and pytest import; else reported skipped with
# the reason.
set(python_skip "")
if(NOT MFSTUDY_PYTHON)
  set(python_skip "MFSTUDY_PYTHON is OFF in this build")
elseif(NOT MFSTUDY_PYTHON_MODULE)
  set(python_skip "the Python module is not built (pybind11-dev, python3-dev)")
else()
  execute_process(COMMAND ${MFSTUDY_PYTHON_EXECUTABLE} -c "import numpy, pandas, pytest"
                  RESULT_VARIABLE python_imports OUTPUT_QUIET ERROR_QUIET)
  if(NOT python_imports EQUAL 0)
    set(python_skip "numpy, pandas or pytest do not import in ${MFSTUDY_PYTHON_EXECUTABLE}")
  endif()
endif()
if(python_skip STREQUAL "")
  add_test(NAME python_module_test
           COMMAND ${MFSTUDY_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module_test PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${MFSTUDY_PYTHON_DIR};MFSTUDY_SOURCE_DIR=${PROJECT_SOURCE_DIR};MFSTUDY_BINARY=$<TARGET_FILE:mfstudy>;MFSTUDY_BUILD_DIR=${CMAKE_BINARY_DIR}")
else()
  add_skipped_test(python_module_test python "${python_skip}")
endif()
