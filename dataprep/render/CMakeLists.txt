# Pictures people can open: stick-figure GIF animations, PNG key-frame strips, training
# curves as PNG, and report.html (its script and style are embedded at configure time).
find_package(ZLIB REQUIRED)
mg_component(dataprep_render DEPS mg_core mg_dataprep_motion ZLIB::ZLIB)

set(assets ${CMAKE_CURRENT_SOURCE_DIR}/report_page.js ${CMAKE_CURRENT_SOURCE_DIR}/report_page.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${assets} ${CMAKE_CURRENT_SOURCE_DIR}/report_assets.cpp.in)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_page.js MG_REPORT_PAGE_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_page.css MG_REPORT_PAGE_CSS)
configure_file(report_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp @ONLY)
target_sources(mg_dataprep_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
