#pragma once
/// @file embedded_web.hpp The viewer page's own sources (tools/viewer/web/), compiled into the
/// binary by CMake (embedded_web.cpp.in) so that uavinspect-view does not need the source tree.

namespace uavinspect::viewer {

const char* web_html();  ///< web/viewer.html: the template with the @...@ slots
const char* web_css();   ///< web/viewer.css
const char* web_js();    ///< web/viewer.js

}  // namespace uavinspect::viewer
