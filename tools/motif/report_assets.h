// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace motif::cli {

// The report page template (report_page.html, with @MOTIF_TITLE@, @MOTIF_DATA@ and
// @MOTIF_SCRIPT@ placeholders) and its script (report_page.js), embedded at build time by
// embed_assets.cmake.
std::string_view ReportPageHtml();
std::string_view ReportPageJs();

}  // namespace motif::cli
