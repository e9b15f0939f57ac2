# uvd_report: figures for researchers (distance curves, contact sheets) drawn with OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs freetype)
find_package(fmt REQUIRED)

add_library(uvd_report
  bar_chart.cpp
  contact_sheet.cpp
  decomposition_report.cpp
  plot.cpp
  text.cpp
)
uvd_layer_headers(uvd_report PUBLIC daemon/report)
target_include_directories(uvd_report SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uvd_report
  PUBLIC uvd_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
