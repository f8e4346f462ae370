# libFuzzer targets (scripts/fuzz.sh builds them with clang): the study reader,
# identify's CSV reader with its fit, the URDF loader, the mesh loader, the
# run cache's entry reader and merge's shard reader.
foreach(fuzzer study_reader_fuzz contact_log_fuzz urdf_fuzz mesh_fuzz
        cache_entry_fuzz shard_header_fuzz)
  add_executable(${fuzzer} ${fuzzer}.cc)
  target_include_directories(${fuzzer} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${fuzzer} PRIVATE MFSTUDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(study_reader_fuzz PRIVATE mfstudy_config)
target_link_libraries(contact_log_fuzz PRIVATE mfstudy_identify)
target_link_libraries(urdf_fuzz PRIVATE mfstudy_model)
target_link_libraries(mesh_fuzz PRIVATE mfstudy_surfaces)
target_link_libraries(cache_entry_fuzz PRIVATE mfstudy_app)
target_link_libraries(shard_header_fuzz PRIVATE mfstudy_app)
