add_library(mfstudy_report html_report.cc osmesa_renderer.cc plot.cc text_overlay.cc)
target_include_directories(mfstudy_report PUBLIC ${PROJECT_SOURCE_DIR})
# OSMesa first and never libGL/OpenGL::GL: glvnd would swallow the GL calls.
target_link_libraries(mfstudy_report PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
                      PRIVATE PkgConfig::OSMESA PkgConfig::GLU PkgConfig::FREETYPE PkgConfig::FONTCONFIG
                              PNG::PNG ${GIF_LIBRARIES})
target_include_directories(mfstudy_report PRIVATE ${GIF_INCLUDE_DIRS})
target_compile_definitions(mfstudy_report PRIVATE MFSTUDY_LIBRARY_VERSIONS="Simbody ${Simbody_VERSION}, CGAL ${CGAL_VERSION}, Ceres ${Ceres_VERSION}, Eigen ${Eigen3_VERSION}, nlohmann_json ${nlohmann_json_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
