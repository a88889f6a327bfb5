// Names compared as Unicode's canonical equivalence sees them, for the letters names use most.
#pragma once

#include <string>
#include <utility>

namespace findpath {

// The canonical decomposition of a precomposed Latin, Greek or Cyrillic letter into a letter and
// a combining mark ({c, 0} for any other code point, and for those letters' own parts).
std::pair<char32_t, char32_t> decomposition(char32_t c);

// UTF-8 `utf8` with those letters decomposed, recursively (NFD for them; marks are not
// reordered): two names that differ only in composed against decomposed accents ("\u00e9" and
// "e\u0301") give the same text. In format.cpp, beside the UTF-8 decoding.
std::string decomposedLetters(const std::string& utf8);

}  // namespace findpath
