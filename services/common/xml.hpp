#pragma once
/// Text for XML documents (the SVG plots of the CLI and the campaign runner).

#include <string>
#include <string_view>

namespace swarmtwin {

/// text with &, <, >, " and ' replaced by entities, and control characters other than tab and
/// newline (not allowed in XML 1.0) dropped.
std::string EscapeXml(std::string_view text);

}  // namespace swarmtwin
