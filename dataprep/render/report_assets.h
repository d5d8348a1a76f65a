#pragma once
// The script and style of report.html (report_page.js, report_page.css beside this
// file), embedded into the library when CMake configures it.

namespace mg {

const char* report_page_js();
const char* report_page_css();

}  // namespace mg
