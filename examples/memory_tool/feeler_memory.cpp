// feeler_memory: inspect, verify, dump, correct, compact and merge memory journals. The commands
// live in memory_tool.hpp so the tests run them in-process; README.md beside this file describes them and the
// merge semantics.
#include <iostream>
#include <string>
#include <vector>

#include "memory_tool.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return feeler::memory_tool::run(args, std::cout, std::cerr);
}
