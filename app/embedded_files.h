// SPDX-License-Identifier: MIT
#pragma once

#include <map>
#include <string>

namespace ecvgrasp {

// The report templates, CSS and JS from report_templates/, compiled into the binary
// (see cmake/embed_files.cmake): relative file name -> bytes.
const std::map<std::string, std::string>& EmbeddedFiles();

}  // namespace ecvgrasp
