add_library(mfstudy_report osmesa_renderer.cc plot.cc text_overlay.cc)
target_include_directories(mfstudy_report PUBLIC ${PROJECT_SOURCE_DIR})
# OSMesa first and never libGL/OpenGL::GL: glvnd would swallow the GL calls.
target_link_libraries(mfstudy_report PUBLIC Eigen3::Eigen
                      PRIVATE PkgConfig::OSMESA PkgConfig::GLU PkgConfig::FREETYPE PkgConfig::FONTCONFIG
                              PNG::PNG ${GIF_LIBRARIES})
target_include_directories(mfstudy_report PRIVATE ${GIF_INCLUDE_DIRS})
