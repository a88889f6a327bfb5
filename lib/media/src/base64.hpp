// Base64 (RFC 4648, with padding): images embedded in the page, samples in the replay's data.
#pragma once

#include <string>

namespace findpath {

std::string base64(const std::string& in);

}  // namespace findpath
