# The contact laws: Eigen only, shared by the plant and identification.
add_library(mfstudy_contact_law contact_law.cc)
target_include_directories(mfstudy_contact_law PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_contact_law PUBLIC Eigen3::Eigen)

add_library(mfstudy_model robot_model.cc kinematics.cc joint_servo.cc plant.cc
                          plant_engines.cc)
target_include_directories(mfstudy_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_model
  PUBLIC Eigen3::Eigen mfstudy_surfaces mfstudy_contact_law
  PRIVATE SimTKsimbody SimTKmath SimTKcommon urdfdom::urdfdom_model
          console_bridge::console_bridge)
mfstudy_uses_simbody(plant.cc)

# The second engine, where the build has MuJoCo (its types in one unit).
if(MFSTUDY_HAVE_MUJOCO)
  target_sources(mfstudy_model PRIVATE mujoco_plant.cc)
  target_compile_definitions(mfstudy_model PUBLIC MFSTUDY_HAVE_MUJOCO)
  target_link_libraries(mfstudy_model PRIVATE mujoco::mujoco)
endif()

# Start poses from requests (Ceres; its headers in this one unit).
add_library(mfstudy_ik inverse_kinematics.cc)
target_include_directories(mfstudy_ik PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_ik PUBLIC mfstudy_model PRIVATE Ceres::ceres)
