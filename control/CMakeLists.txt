# control/ depends on Eigen and the contact laws (model/contact_law.h, Eigen
# only) whose ranges its estimators keep.
add_library(mfstudy_control adaptive_kf_estimator.cc force_loop_model.cc hunt_crossley_kf_estimator.cc
            jmpi_controller.cc kalman_kf_estimator.cc kf_estimator.cc motion_force_qp.cc
            kf_estimator_factory.cc primal_dual_certificate.cc rls_kf_estimator.cc
            rnn_solver.cc)
target_include_directories(mfstudy_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mfstudy_control PUBLIC Eigen3::Eigen mfstudy_contact_law)
