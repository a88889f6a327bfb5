// Names compared as Unicode's canonical equivalence sees them, for the letters names use most.
#pragma once

#include <string>

namespace findpath {

// UTF-8 `utf8` with its precomposed Latin, Greek and Cyrillic letters decomposed into a letter and
// combining marks (NFD for those letters; marks are not reordered): two names that differ only
// in composed against decomposed accents ("\u00e9" and "e\u0301") give the same text.
std::string decomposedLetters(const std::string& utf8);

}  // namespace findpath
