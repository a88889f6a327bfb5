// Numbers and counts as findpath writes them.
#include <catch2/catch.hpp>

#include "findpath/core/format.hpp"

using namespace findpath;

TEST_CASE("A count says one thing in the singular", "[format]") {
  CHECK(countOf(1, "object", "objects") == "1 object");
  CHECK(countOf(0, "object", "objects") == "0 objects");
  CHECK(countOf(2, "body", "bodies") == "2 bodies");
}
