# uvd_sim: the MuJoCo kitchen, its EGL renderer, the scripted expert and the episode folders
# (written and read);
# uvd-sim: the command-line simulator that also attaches to the bus.
find_package(mujoco REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)

# The scene is compiled into the library so the binaries run from anywhere.
set(KITCHEN_XML_PATH ${CMAKE_CURRENT_SOURCE_DIR}/assets/kitchen.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${KITCHEN_XML_PATH})
file(READ ${KITCHEN_XML_PATH} KITCHEN_XML)
configure_file(kitchen_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/kitchen_scene.cpp @ONLY)

add_library(uvd_sim
  ${CMAKE_CURRENT_BINARY_DIR}/kitchen_scene.cpp
  subtask.cpp
  kitchen_env.cpp
  renderer.cpp
  expert.cpp
  episode.cpp
  episode_folder.cpp
  quality.cpp
  demo_report.cpp
)
uvd_layer_headers(uvd_sim PUBLIC sim)
target_include_directories(uvd_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uvd_sim
  PUBLIC mujoco::mujoco Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE uvd_io EGL)
target_link_libraries(uvd_sim PUBLIC uvd_core uvd_encode uvd_proto PRIVATE uvd_report)

add_executable(uvd-sim
  app/main.cpp
  app/sim_options.cpp
  app/render_command.cpp
  app/generate_command.cpp
  app/quality_command.cpp
  app/record_command.cpp
  app/rollout_command.cpp
  app/expert_command.cpp
)
target_link_libraries(uvd-sim PRIVATE uvd_sim uvd_client uvd_term uvd_options uvd_proto CLI11::CLI11)
install(TARGETS uvd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
