# libFuzzer targets (issue 6), built with clang when RANGEBREP_FUZZ is on
# (`make fuzz`): fuzz_<name> for each target of fuzz_targets.h.
set(RANGEBREP_FUZZ_TARGETS
  depth_image:DepthImage abw_range:AbwRange camera_json:CameraJson
  scene_json:SceneJson poses_json:PosesJson mesh:Mesh
  reconstruction:Reconstruction)
foreach(pair ${RANGEBREP_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 function)
  add_executable(fuzz_${name} fuzz_main.cc fuzz_targets.cc)
  target_compile_definitions(fuzz_${name} PRIVATE
    RANGEBREP_FUZZ_TARGET=${function})
  target_link_libraries(fuzz_${name} PRIVATE rangebrep)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
