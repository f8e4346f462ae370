add_library(mfstudy_surfaces surface.cc plane_surface.cc cylinder_surface.cc mesh_generators.cc mesh_surface.cc sphere_surface.cc)
target_include_directories(mfstudy_surfaces PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_surfaces PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
