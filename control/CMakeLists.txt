# control/ depends on Eigen only.
add_library(mfstudy_control jmpi_controller.cc motion_force_qp.cc
            primal_dual_certificate.cc rnn_solver.cc)
target_include_directories(mfstudy_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_control PUBLIC Eigen3::Eigen)
