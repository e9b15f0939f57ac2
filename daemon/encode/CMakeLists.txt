# uvd_encode: image files and videos, preprocessing presets and frozen visual encoders (OpenCV
# dnn for ONNX, libtorch for TorchScript);
# the wire decoder itself is proto_lcm's uvd_image_codec.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn)
find_package(OpenSSL REQUIRED)
find_package(fmt REQUIRED)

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
  sidecar_encoder.cpp
)
uvd_layer_headers(uvd_encode PUBLIC daemon/encode)
target_include_directories(uvd_encode SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uvd_encode
  PUBLIC uvd_core uvd_image_codec ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE OpenSSL::Crypto fmt::fmt nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
# Position-independent: the TorchScript plugin below links a copy of it.
set_target_properties(uvd_encode PROPERTIES POSITION_INDEPENDENT_CODE ON)

# uvd_torchscript: the TorchScript encoder (libtorch; ViTs, which OpenCV 4.6 dnn cannot import),
# a shared library that make_encoder() loads with dlopen the first time a torchscript: encoder
# is asked for. Linked into every program, libtorch's static initialisers would cost each of
# them about a second at start-up, `uvd --help` included. Its copy of uvd_encode stays inside
# it (--exclude-libs). Searched for next to the program: ../lib in the build tree, the install's
# library folder, or $UVD_PLUGIN_DIR.
find_package(Torch REQUIRED)
add_library(uvd_torchscript SHARED torchscript_encoder.cpp)
target_link_libraries(uvd_torchscript PRIVATE uvd_encode fmt::fmt ${TORCH_LIBRARIES})
target_link_options(uvd_torchscript PRIVATE -Wl,--exclude-libs,ALL)
file(RELATIVE_PATH UVD_INSTALLED_PLUGIN_DIR /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR}/uvd)
file(RELATIVE_PATH UVD_BUILD_PLUGIN_DIR ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
     ${CMAKE_LIBRARY_OUTPUT_DIRECTORY})
# The shipped kitchen progress encoder (encoder spec `kitchen`, trained by
# deploy/train_progress_encoder.py; its card and loss curve beside it): the install's
# share/uvd/models relative to the program, else the source tree's sim/assets/models.
set(UVD_MODEL_SOURCE_DIR ${PROJECT_SOURCE_DIR}/sim/assets/models)
file(RELATIVE_PATH UVD_INSTALLED_MODEL_DIR /${CMAKE_INSTALL_BINDIR}
     /${CMAKE_INSTALL_DATADIR}/uvd/models)
target_compile_definitions(uvd_encode PRIVATE
  UVD_PLUGIN_DIRS_FROM_PROGRAM="${UVD_BUILD_PLUGIN_DIR}:${UVD_INSTALLED_PLUGIN_DIR}"
  UVD_MODEL_DIRS_FROM_PROGRAM="${UVD_INSTALLED_MODEL_DIR}"
  UVD_SOURCE_MODEL_DIR="${UVD_MODEL_SOURCE_DIR}")
install(TARGETS uvd_torchscript LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/uvd)
install(FILES ${UVD_MODEL_SOURCE_DIR}/kitchen.pt ${UVD_MODEL_SOURCE_DIR}/kitchen.json
              ${UVD_MODEL_SOURCE_DIR}/kitchen.card.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/uvd/models)
