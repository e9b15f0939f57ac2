# uvd_client: the library robot stacks, simulators and policies link to talk to uvdd.
add_library(uvd_client uvd_client.cpp)
target_include_directories(uvd_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uvd_client PUBLIC uvd_lcm_types uvd_proto uvd_image_codec uvd_bus)

# Example: follow a task with frames from a video or an image folder and print the rewards.
add_executable(uvd_client_example example.cpp)
target_link_libraries(uvd_client_example PRIVATE uvd_client uvd_encode uvd_options)
