add_library(mfstudy_report plot.cc)
target_include_directories(mfstudy_report PUBLIC ${PROJECT_SOURCE_DIR})
