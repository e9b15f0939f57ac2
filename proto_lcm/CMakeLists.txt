# LCM message types: generated at build time into the build tree.
#   uvd_lcm_types  INTERFACE target with the generated C++ headers (#include "uvd/frame_t.hpp").
#   uvd_lcm_jar    build/share/java/uvd_lcm_types.jar, the Java classes lcm-spy needs.
#   uvd_lcm_python build/python/uvdpy/msg/{uvd,bot_core}/, the Python classes (lcm-gen -p) as
#                  part of the Python package uvdpy (clients/python): they encode and decode
#                  without the `lcm` module; installed with it.
find_program(LCM_GEN lcm-gen REQUIRED)
find_program(JAVAC javac)
find_program(JAR jar)
find_library(LCM_LIBRARY lcm REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
set(LCM_JAVA_JAR /usr/share/java/lcm.jar CACHE FILEPATH "lcm.jar for compiling the Java types")

file(GLOB UVD_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uvd/*.lcm)
file(GLOB BOT_CORE_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bot_core/*.lcm)
set(LCM_FILES ${UVD_LCM_FILES} ${BOT_CORE_LCM_FILES})

set(LCM_GEN_DIR ${CMAKE_BINARY_DIR}/lcm_gen)
set(LCM_CPP_DIR ${LCM_GEN_DIR}/cpp)
set(LCM_JAVA_DIR ${LCM_GEN_DIR}/java)

# The folder holding the Python package uvdpy (PYTHONPATH=build/python): its message types,
# generated here as uvdpy.msg.uvd and uvdpy.msg.bot_core, and its extension (clients/python).
set(UVD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Root of the Python package uvdpy")
set(UVD_LCM_PYTHON_PARENT uvdpy.msg CACHE INTERNAL "The Python package of the message types")
set(UVD_LCM_PYTHON_DIR ${UVD_PYTHON_DIR}/uvdpy/msg)

set(cpp_headers "")
set(java_sources "")
set(python_modules "")
foreach(f ${LCM_FILES})
  get_filename_component(pkg ${f} DIRECTORY)
  get_filename_component(pkg ${pkg} NAME)
  get_filename_component(type ${f} NAME_WE)
  list(APPEND cpp_headers ${LCM_CPP_DIR}/${pkg}/${type}.hpp)
  list(APPEND java_sources ${LCM_JAVA_DIR}/${pkg}/${type}.java)
  list(APPEND python_modules ${UVD_LCM_PYTHON_DIR}/${pkg}/${type}.py)
endforeach()

add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${LCM_CPP_DIR} ${LCM_FILES}
  DEPENDS ${LCM_FILES}
  COMMENT "lcm-gen: C++ message types"
  VERBATIM)
add_custom_target(uvd_lcm_cpp DEPENDS ${cpp_headers})

add_custom_command(
  OUTPUT ${python_modules}
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lcm_gen_python.sh ${LCM_GEN} ${UVD_PYTHON_DIR}
          ${UVD_LCM_PYTHON_PARENT} ${LCM_FILES}
  DEPENDS ${LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/lcm_gen_python.sh
  COMMENT "lcm-gen: Python message types"
  VERBATIM)
add_custom_target(uvd_lcm_python ALL DEPENDS ${python_modules})
# Installed: the generated C++ headers beside the client's (P/include/uvd/uvd/*.hpp); the
# Python types with the package uvdpy (clients/python).
install(DIRECTORY ${LCM_CPP_DIR}/uvd ${LCM_CPP_DIR}/bot_core
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/uvd)

add_library(uvd_lcm_types INTERFACE)
add_dependencies(uvd_lcm_types uvd_lcm_cpp)
# SYSTEM: warnings in lcm-gen output are not ours to fix.
target_include_directories(uvd_lcm_types SYSTEM INTERFACE $<BUILD_INTERFACE:${LCM_CPP_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd> ${LCM_INCLUDE_DIR})
target_link_libraries(uvd_lcm_types INTERFACE $<BUILD_INTERFACE:${LCM_LIBRARY}> $<INSTALL_INTERFACE:lcm>)

if(JAVAC AND JAR AND EXISTS ${LCM_JAVA_JAR})
  set(UVD_LCM_JAR ${CMAKE_BINARY_DIR}/share/java/uvd_lcm_types.jar
      CACHE INTERNAL "Jar of the generated Java message types")
  set(class_dir ${LCM_GEN_DIR}/classes)
  add_custom_command(
    OUTPUT ${UVD_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${LCM_JAVA_DIR} ${class_dir}
    COMMAND ${LCM_GEN} --java --jpath ${LCM_JAVA_DIR} ${LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${class_dir} ${CMAKE_BINARY_DIR}/share/java
    COMMAND ${JAVAC} -nowarn -cp ${LCM_JAVA_JAR} -d ${class_dir} ${java_sources}
    COMMAND ${JAR} cf ${UVD_LCM_JAR} -C ${class_dir} .
    DEPENDS ${LCM_FILES}
    COMMENT "lcm-gen + javac: uvd_lcm_types.jar for lcm-spy"
    VERBATIM)
  add_custom_target(uvd_lcm_jar ALL DEPENDS ${UVD_LCM_JAR})
else()
  message(WARNING "javac/jar or ${LCM_JAVA_JAR} missing: the lcm-spy jar is not built")
endif()

# uvd_proto: the rest of the wire contract in C++: channel names, the default LCM URL, the
# error codes, the goal/reward mode names, stream and task ids, the paging of long lists, the
# task file, the action size of sim_action_t and the checks of input bytes before decoding. Needs
# only the generated types.
find_package(fmt REQUIRED)
add_library(uvd_proto channels.h sim_action.h error_code.cpp ids.cpp lcm_url.cpp modes.cpp paging.cpp shard.cpp task_file.cpp
                      wire_check.cpp)
uvd_layer_headers(uvd_proto PUBLIC proto_lcm)
target_include_directories(uvd_proto PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd>)
target_link_libraries(uvd_proto PUBLIC uvd_lcm_types PRIVATE fmt::fmt)

# uvd_image_codec: the wire-image codec, uvd.image_data_t / bot_core.image_t <-> OpenCV RGB
# images (JPEG, PNG, raw with row stride), caps checked before any pixel is decoded. Needs only
# the generated types and OpenCV core/imgproc/imgcodecs, so the client library stays light.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# libjpeg directly for JPEG, so that its corrupt-data warnings can be errors (imdecode hides them).
find_package(JPEG REQUIRED)
add_library(uvd_image_codec image_decode.cpp image_codec.cpp jpeg_strict.cpp)
uvd_layer_headers(uvd_image_codec PUBLIC proto_lcm)
target_include_directories(uvd_image_codec PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/uvd>)
target_link_libraries(uvd_image_codec
  PUBLIC uvd_lcm_types opencv_core opencv_imgproc opencv_imgcodecs PRIVATE fmt::fmt JPEG::JPEG)
