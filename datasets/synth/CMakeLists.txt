# The generator of physically plausible nuScenes-format datasets (world, LiDAR, cameras, masks, tables).
add_library(sotbench_synth agent_motion.cpp agent_shapes.cpp annotation_model.cpp box_fit.cpp
  camera_view.cpp config.cpp generator.cpp image_writer.cpp lidar.cpp path.cpp realism.cpp
  record_targets.cpp rig.cpp scene.cpp segmentor.cpp segmentor_params.cpp shapes.cpp world.cpp)
target_link_libraries(sotbench_synth
  PUBLIC sotbench_core sotbench_contracts sotbench_masks sotbench_nuscenes ${OpenCV_LIBS}
  PRIVATE TBB::tbb sotbench_warnings)

# Embed the presets (configs/presets/*.json) and the real rig calibration (configs/rig_nuscenes.json)
# so `sotbench generate --preset NAME` needs no files at run time.
file(GLOB preset_files CONFIGURE_DEPENDS ${SOTBENCH_ROOT}/configs/presets/*.json)
list(SORT preset_files)
set(SYNTH_PRESET_ENTRIES "")
foreach(f ${preset_files})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND SYNTH_PRESET_ENTRIES "    {\"${name}\", R\"sotjson(${text})sotjson\"},\n")
endforeach()
file(READ ${SOTBENCH_ROOT}/configs/rig_nuscenes.json SYNTH_RIG_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${preset_files} ${SOTBENCH_ROOT}/configs/rig_nuscenes.json)
configure_file(presets_embedded.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/datasets/synth/presets_embedded.hpp @ONLY)
target_include_directories(sotbench_synth PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
