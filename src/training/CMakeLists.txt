# Training of the learned trackers (`sotbench train`, README.md here), above the trackers: it reads
# the dataset and makes cues, which a tracker never does, so sotbench_trackers links neither. Two
# parts, when libtorch is found (SOTBENCH_HAVE_TORCH):
# - sotbench_training, without torch: the training config and its reader, the loss-curve PNG, and
#   train(), which calls into the module (module.cpp);
# - train.cpp and training_entry.cpp, compiled into the learned trackers' module
#   (src/trackers/learned/CMakeLists.txt) beside the networks they train, behind their own table.
if(SOTBENCH_HAVE_TORCH)
  add_library(sotbench_training train_config.cpp loss_plot.cpp module.cpp)
  target_link_libraries(sotbench_training
    PUBLIC sotbench_core sotbench_nuscenes sotbench_cues sotbench_trackers
    PRIVATE ${OpenCV_LIBS} sotbench_masks sotbench_warnings)
  target_sources(sotbench_learned PRIVATE train.cpp training_entry.cpp)
  target_link_libraries(sotbench_learned PRIVATE sotbench_training)
endif()
