# uvd_encode: image files and videos, preprocessing presets and frozen visual encoders (OpenCV
# dnn for ONNX, libtorch for TorchScript);
# the wire decoder itself is proto_lcm's uvd_image_codec.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn)
find_package(OpenSSL REQUIRED)
find_package(fmt REQUIRED)
# libtorch for TorchScript encoders (ViTs, which OpenCV 4.6 dnn cannot import); only
# torchscript_encoder.cpp includes it.
find_package(Torch REQUIRED)

add_library(uvd_encode
  encoder.cpp
  encoder_factory.cpp
  frame_source.cpp
  hash.cpp
  image_file.cpp
  onnx_encoder.cpp
  pipeline.cpp
  pixel_encoder.cpp
  preset.cpp
  resize.cpp
  sidecar.cpp
  torchscript_encoder.cpp
)
target_include_directories(uvd_encode PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(uvd_encode SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uvd_encode
  PUBLIC uvd_image_codec ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE OpenSSL::Crypto fmt::fmt nlohmann_json::nlohmann_json Threads::Threads ${TORCH_LIBRARIES})
