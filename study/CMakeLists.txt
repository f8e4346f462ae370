add_library(mfstudy_study case_figures.cc case_frames.cc config.cc experiments.cc identify.cc paper_comparison.cc publish.cc qp_certificate.cc run_log.cc
  runner.cc study_driver.cc)
target_include_directories(mfstudy_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_study
  PUBLIC mfstudy_control mfstudy_model mfstudy_surfaces mfstudy_report nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 Threads::Threads CGAL::CGAL Ceres::ceres)

add_executable(mfstudy main.cc)
target_link_libraries(mfstudy PRIVATE mfstudy_study)
