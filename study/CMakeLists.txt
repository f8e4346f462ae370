# study/ in rooms, each a library; the arrows of docs/architecture.md:
#   config  ← run ← experiments ← app
#   certify ← run;  identify ← run, experiments, app;  run ← case_report ← app

# The loader: study files, their blocks and the inputs they name.
add_library(mfstudy_config
  config/config.cc config/experiment_spec.cc config/paper_spec.cc config/run_blocks.cc
  config/surface_config.cc config/sweep.cc)
target_include_directories(mfstudy_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_config
  PUBLIC mfstudy_control mfstudy_model mfstudy_surfaces nlohmann_json::nlohmann_json
  PRIVATE mfstudy_ik)

# The exact QP solver that certifies the controller (CGAL inside).
add_library(mfstudy_certify certify/qp_certificate.cc)
target_include_directories(mfstudy_certify PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_certify PUBLIC mfstudy_control PRIVATE CGAL::CGAL)

# Contact-law identification (Ceres inside).
add_library(mfstudy_identify identify/identify.cc)
target_include_directories(mfstudy_identify PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_identify PUBLIC mfstudy_contact_law PRIVATE Ceres::ceres)

# One run: the loop, its controllers, sensors, reference, log and metrics.
add_library(mfstudy_run
  run/force_loop_prediction.cc run/force_stability.cc
  run/jmpi_tick_controller.cc run/link_clearance.cc run/metrics.cc run/reference.cc
  run/rnn_tick_controller.cc run/run_log.cc run/run_metrics.cc run/run_outcome.cc run/runner.cc run/sensors.cc
  run/stiffness_segments.cc run/task_state.cc run/tick_controller.cc)
target_include_directories(mfstudy_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_run PUBLIC mfstudy_config
                      PRIVATE mfstudy_certify mfstudy_identify ZLIB::ZLIB)

# Experiments over runs (identify-then-control, identification accuracy).
add_library(mfstudy_experiments experiments/experiments.cc)
target_include_directories(mfstudy_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_experiments PUBLIC mfstudy_run mfstudy_identify)

# A case's report: figures, 3-D frames, the paper comparison.
add_library(mfstudy_case_report
  case_report/case_figures.cc case_report/case_frames.cc
  case_report/not_ok_groups.cc case_report/paper_comparison.cc
  case_report/sweep_report.cc)
target_include_directories(mfstudy_case_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_case_report PUBLIC mfstudy_run mfstudy_report)

# The study's HTML pages (index.html, the compare page), one file per section.
add_library(mfstudy_page
  page/case_section.cc page/compare_page.cc page/front_section.cc
  page/index_page.cc page/kf_segments_section.cc page/page_format.cc
  page/sweep_section.cc)
target_include_directories(mfstudy_page PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_page PUBLIC mfstudy_run PRIVATE mfstudy_case_report)
target_compile_definitions(mfstudy_page PRIVATE MFSTUDY_LIBRARY_VERSIONS="Simbody ${Simbody_VERSION}, CGAL ${CGAL_VERSION}, Ceres ${Ceres_VERSION}, Eigen ${Eigen3_VERSION}, nlohmann_json ${nlohmann_json_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# The program's version and commit, regenerated at every build (one small unit
# recompiles when the commit changes).
set(MFSTUDY_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/mfstudy_version.h)
add_custom_target(mfstudy_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DVERSION=${PROJECT_VERSION} -DOUT=${MFSTUDY_VERSION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/app/version.cmake
  BYPRODUCTS ${MFSTUDY_VERSION_HEADER}
  COMMENT "mfstudy version header")

# The application: the study driver, publishing, the subcommands, main.
add_library(mfstudy_app
  app/cli.cc app/compare_command.cc app/identify_command.cc app/merge_command.cc
  app/file_digest.cc app/publish.cc app/run_cache.cc app/study_driver.cc
  app/version.cc)
add_dependencies(mfstudy_app mfstudy_version)
target_include_directories(mfstudy_app PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(mfstudy_app
  PUBLIC mfstudy_config
  PRIVATE mfstudy_case_report mfstudy_experiments mfstudy_identify mfstudy_page
          CLI11::CLI11 OpenSSL::Crypto Threads::Threads ZLIB::ZLIB)

# The rooms' units share most of their headers (the study's config, Eigen,
# nlohmann_json: about 3.5 s a unit), so each room compiles as a unity build
# (docs/benchmarks.md, "The build"); certify and identify hold one heavy
# unit each.
set_target_properties(mfstudy_config mfstudy_run mfstudy_case_report mfstudy_page mfstudy_app
                      PROPERTIES UNITY_BUILD ${MFSTUDY_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 4)
# g++ takes a unit's included .cc files for headers, whose classes must not
# hold a type of the file's own anonymous namespace; in a unity unit they
# may.
foreach(room mfstudy_config mfstudy_run mfstudy_case_report mfstudy_page mfstudy_app)
  target_compile_options(${room} PRIVATE
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
endforeach()

add_executable(mfstudy app/main.cc)
target_link_libraries(mfstudy PRIVATE mfstudy_app)
