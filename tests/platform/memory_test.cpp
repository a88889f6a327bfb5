// What the machine has: the memory a run may plan on.
#include <catch2/catch.hpp>
#include <cstdlib>

#include "findpath/platform/memory.hpp"

using namespace findpath;

TEST_CASE("FINDPATH_MEMORY_LIMIT lowers what is available, and junk there is refused",
          "[platform][memory]") {
  ::unsetenv("FINDPATH_MEMORY_LIMIT");
  const double machine = availableMemory();
  CHECK(machine > 0.0);
  ::setenv("FINDPATH_MEMORY_LIMIT", "3M", 1);
  CHECK(availableMemory() == 3.0 * 1024 * 1024);
  ::setenv("FINDPATH_MEMORY_LIMIT", "1g", 1);
  if (machine > 2.0 * 1024 * 1024 * 1024) CHECK(availableMemory() == 1024.0 * 1024 * 1024);
  for (const char* junk : {"abc", "12Q", "-5M", "0", "M"}) {
    ::setenv("FINDPATH_MEMORY_LIMIT", junk, 1);
    INFO(junk);
    CHECK_THROWS_WITH(availableMemory(),
                      std::string("FINDPATH_MEMORY_LIMIT: expected a size in bytes such as 4G, "
                                  "512M or 1000000, got \"") +
                          junk + "\"");
  }
  ::unsetenv("FINDPATH_MEMORY_LIMIT");
  CHECK(availableMemory() == Approx(machine).epsilon(0.05));
}
