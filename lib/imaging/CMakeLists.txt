# Frames -> interface: frame sources (folders, video), thresholding, interface extraction, and the
# synthetic frame generator used by tests and by `fingering synth frames`.
add_library(fingering_imaging
  src/frame_source.cpp
  src/frame_decode.cpp
  src/jpeg_decode.cpp
  src/frame_clock.cpp
  src/segment.cpp
  src/interface.cpp
  src/runs.cpp
  src/synth.cpp
  src/synth_render.cpp
  src/synth_write.cpp
  src/history.cpp)
add_library(fingering::imaging ALIAS fingering_imaging)
target_include_directories(fingering_imaging
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_imaging PUBLIC cxx_std_20)
# opencv_core is PUBLIC because cv::Mat appears in the public headers.
target_link_libraries(fingering_imaging
  PUBLIC fingering::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json
          ZLIB::ZLIB JPEG::JPEG)
fingering_set_warnings(fingering_imaging)
fingering_module_tests(imaging opencv_imgproc opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json)
