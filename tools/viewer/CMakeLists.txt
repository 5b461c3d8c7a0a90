# uavinspect-view's library (docs/viewer.md): the page's sources in web/ are compiled in
# (embedded_web.cpp, generated here at configure time; editing them re-runs the configure step),
# three.js is read from Debian's libjs-three when a page is made.
set(VIEWER_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${VIEWER_WEB}/viewer.html ${VIEWER_WEB}/viewer.css ${VIEWER_WEB}/viewer.js)
file(READ ${VIEWER_WEB}/viewer.html VIEWER_HTML)
file(READ ${VIEWER_WEB}/viewer.css VIEWER_CSS)
file(READ ${VIEWER_WEB}/viewer.js VIEWER_JS)
foreach(part VIEWER_HTML VIEWER_CSS VIEWER_JS)
  string(FIND "${${part}}" ")uavinspect_web" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "tools/viewer/web: ${part} contains ')uavinspect_web', the raw string's end")
  endif()
endforeach()
configure_file(embedded_web.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp @ONLY)

find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # base64 of the typed arrays (EVP_EncodeBlock)
add_library(uavinspect_viewer STATIC viewer.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp)
target_include_directories(uavinspect_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uavinspect_viewer PUBLIC uavinspect_run_files PRIVATE OpenSSL::Crypto
                      uavinspect_warnings)
