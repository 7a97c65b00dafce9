file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The report page is kept as a real HTML file and compiled into the library.
set(report_template ${CMAKE_CURRENT_SOURCE_DIR}/run_report.html)
set(report_source ${CMAKE_CURRENT_BINARY_DIR}/run_report_template.cpp)
add_custom_command(OUTPUT ${report_source}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${report_template} -DOUTPUT=${report_source}
          -DNS=stepaside::eval -DNAME=kRunReportTemplate -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${report_template} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)

stepaside_library(stepaside_eval
  SOURCES ${sources} ${report_source}
  DEPS stepaside_sim stepaside_formats stepaside_lio stepaside_perception stepaside_prediction stepaside_planning stepaside_behavior stepaside_pipeline spdlog::spdlog)
