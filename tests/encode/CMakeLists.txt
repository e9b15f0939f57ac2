# Tests of uvd_encode: real OpenCV decoding of media the tests write themselves
# (uvd_test_media, tests/fixtures).
add_executable(make_test_media make_test_media.cpp)
target_link_libraries(make_test_media PRIVATE uvd_test_media uvd_options)

foreach(name image_file preset encoder frame_source)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE uvd_test_media GTest::gtest_main)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 30)
endforeach()

# The Python side (Debian python3-torch/torchvision/onnx): images made with OpenCV, a random
# ResNet-50 exported with the VIP preset, torch vs `uvd embed` on the same decoded images.
# encode_make_media is the fixture that writes the images, not a test of its own: labelled like
# the tests that require it (python), so a run without them (the sanitizer step's
# `-L 'unit|daemon' -LE python`) no longer runs it alone; ctest runs it first whenever one of
# them runs (even when picked with -R), and none of them if it fails.
set(UVD_ENCODE_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/media)
add_test(NAME encode_make_media
         COMMAND make_test_media ${UVD_ENCODE_TEST_DIR}/images ${UVD_ENCODE_TEST_DIR}/scene.mp4)
set_tests_properties(encode_make_media PROPERTIES FIXTURES_SETUP encode_media LABELS python)
add_test(NAME encode_export_parity
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/deploy/export_encoder.py
                 --preset vip --random-weights --seed 3 --out ${UVD_ENCODE_TEST_DIR}/vip.onnx
                 --parity-images ${UVD_ENCODE_TEST_DIR}/images --uvd $<TARGET_FILE:uvd>
                 --max-rel-err 1e-4 --max-resize-diff 0.01
                 --report ${UVD_ENCODE_TEST_DIR}/parity.json)
set_tests_properties(encode_export_parity PROPERTIES
  FIXTURES_REQUIRED encode_media FIXTURES_SETUP encode_vip_model TIMEOUT 900 LABELS python)

# The CLIP RN50 tower (LIV preset): its attention pooling is the export most at risk in 4.6.
add_test(NAME encode_export_parity_liv
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/deploy/export_encoder.py
                 --preset liv --random-weights --seed 4 --out ${UVD_ENCODE_TEST_DIR}/liv.onnx
                 --parity-images ${UVD_ENCODE_TEST_DIR}/images --uvd $<TARGET_FILE:uvd>
                 --max-rel-err 1e-4 --max-resize-diff 0.01)
set_tests_properties(encode_export_parity_liv PROPERTIES FIXTURES_REQUIRED encode_media
                                                         TIMEOUT 900 LABELS python)

# ViTs through TorchScript (libtorch): DINOv2 ViT-B/14 (layer scale, position grid interpolated
# from 37 x 37) and CLIP ViT-B/32 (its own block layout), torch vs `uvd embed`.
add_test(NAME encode_export_parity_dinov2
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/deploy/export_encoder.py
                 --preset dinov2-vitb14 --random-weights --seed 6
                 --out ${UVD_ENCODE_TEST_DIR}/dinov2-vitb14.pt
                 --parity-images ${UVD_ENCODE_TEST_DIR}/images --uvd $<TARGET_FILE:uvd>
                 --max-rel-err 1e-4 --max-resize-diff 0.01
                 --report ${UVD_ENCODE_TEST_DIR}/parity_dinov2.json)
set_tests_properties(encode_export_parity_dinov2 PROPERTIES
  FIXTURES_REQUIRED encode_media FIXTURES_SETUP encode_torchscript_model TIMEOUT 900
  LABELS python)
add_test(NAME encode_export_parity_clip_vit
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/deploy/export_encoder.py
                 --preset clip-vit-b32 --random-weights --seed 7
                 --out ${UVD_ENCODE_TEST_DIR}/clip-vit-b32.pt
                 --parity-images ${UVD_ENCODE_TEST_DIR}/images --uvd $<TARGET_FILE:uvd>
                 --max-rel-err 1e-4 --max-resize-diff 0.01)
set_tests_properties(encode_export_parity_clip_vit PROPERTIES FIXTURES_REQUIRED encode_media
                                                              TIMEOUT 900 LABELS python)

add_test(NAME encode_export_unit
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_export_encoder.py)
set_tests_properties(encode_export_unit PROPERTIES TIMEOUT 300 LABELS python)

add_executable(onnx_encoder_test onnx_encoder_test.cpp)
target_link_libraries(onnx_encoder_test PRIVATE uvd_test_media GTest::gtest_main)
# Label python: its model comes from the Python export above.
gtest_discover_tests(onnx_encoder_test DISCOVERY_TIMEOUT 30 PROPERTIES
  FIXTURES_REQUIRED encode_vip_model LABELS python
  ENVIRONMENT UVD_TEST_ONNX_MODEL=${UVD_ENCODE_TEST_DIR}/vip.onnx)

add_executable(torchscript_encoder_test torchscript_encoder_test.cpp)
target_link_libraries(torchscript_encoder_test PRIVATE uvd_torchscript uvd_test_media
                                                       GTest::gtest_main)
target_compile_definitions(torchscript_encoder_test PRIVATE UVD_CLI="$<TARGET_FILE:uvd>"
  UVD_PLUGIN_BUILD_DIR="$<TARGET_FILE_DIR:uvd_torchscript>")
add_dependencies(torchscript_encoder_test uvd)
gtest_discover_tests(torchscript_encoder_test DISCOVERY_TIMEOUT 30 PROPERTIES
  FIXTURES_REQUIRED encode_torchscript_model LABELS python
  ENVIRONMENT UVD_TEST_TORCHSCRIPT_MODEL=${UVD_ENCODE_TEST_DIR}/dinov2-vitb14.pt)

# Throughput benchmark (not a ctest): bench_encoders [--model PATH.onnx]
add_executable(bench_encoders bench_encoders.cpp)
target_link_libraries(bench_encoders PRIVATE uvd_test_media uvd_options benchmark::benchmark fmt::fmt
                                             nlohmann_json::nlohmann_json)
target_compile_definitions(bench_encoders PRIVATE UVD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
